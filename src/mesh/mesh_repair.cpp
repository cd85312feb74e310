#include "mesh/mesh_repair.h"

// The only file that includes CGAL's Polygon Mesh Processing (slow to compile).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>

#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using RepairKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SoupPoint = RepairKernel::Point_3;
using Surface = CGAL::Surface_mesh<SoupPoint>;
using Polygon = std::vector<std::size_t>;

struct Soup {
  std::vector<SoupPoint> points;
  std::vector<Polygon> polygons;
};

bool can_repair(const TriangleMesh& mesh) {
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) return false;
  for (const Face& f : mesh.faces)
    for (int v : f)
      if (v < 0 || v >= mesh.num_vertices()) return false;
  return true;
}

bool has_coincident_vertices(const TriangleMesh& mesh) {
  std::vector<std::array<double, 3>> sorted;
  sorted.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) sorted.push_back({p.x(), p.y(), p.z()});
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

void note(RepairReport& report, const std::string& kind, std::size_t count,
          const std::string& text) {
  if (count > 0) report.repairs.push_back({kind, static_cast<int>(count), text});
}

std::string plural(std::size_t count, const std::string& one, const std::string& many) {
  return std::to_string(count) + " " + (count == 1 ? one : many);
}

/// Triangles that name one vertex twice (CGAL's soup step for them is internal, and it is one
/// comparison); after merging duplicated points this also catches triangles whose corners
/// were copies of one point.
std::size_t remove_repeated_corner_faces(Soup& soup) {
  const auto end = std::remove_if(soup.polygons.begin(), soup.polygons.end(), [](const Polygon& p) {
    return p[0] == p[1] || p[1] == p[2] || p[0] == p[2];
  });
  const auto removed = static_cast<std::size_t>(soup.polygons.end() - end);
  soup.polygons.erase(end, soup.polygons.end());
  return removed;
}

/// Did orient_polygon_soup turn triangle `after` against `before` (compared by position: it
/// may have split a point where the surface is pinched)?
bool turned(const Soup& soup, const Polygon& before, const std::vector<SoupPoint>& old_points,
            const Polygon& after) {
  for (int shift = 0; shift < 3; ++shift) {
    bool same = true;
    for (int i = 0; i < 3; ++i)
      same = same && old_points[before[i]] == soup.points[after[(i + shift) % 3]];
    if (same) return false;
  }
  return true;
}

/// Makes neighbouring faces agree; keeps the orientation most faces had in the file (CGAL picks
/// a side per component). Returns how many faces were turned.
std::size_t orient(Soup& soup) {
  const Soup before = soup;
  PMP::orient_polygon_soup(soup.points, soup.polygons);
  std::size_t turned_count = 0;
  for (std::size_t i = 0; i < soup.polygons.size(); ++i)
    turned_count += turned(soup, before.polygons[i], before.points, soup.polygons[i]);
  if (2 * turned_count > soup.polygons.size()) {
    for (Polygon& p : soup.polygons) std::swap(p[1], p[2]);
    turned_count = soup.polygons.size() - turned_count;
  }
  return turned_count;
}

/// Drops every component but the largest when together they are small; returns how many.
std::size_t drop_small_components(Surface& surface, const RepairOptions& options,
                                  std::size_t& dropped_faces) {
  auto component =
      surface.add_property_map<Surface::Face_index, std::size_t>("f:metamorph_component").first;
  const std::size_t count = PMP::connected_components(surface, component);
  dropped_faces = 0;
  if (count < 2) return 0;
  std::vector<std::size_t> faces(count, 0);
  for (Surface::Face_index f : surface.faces()) ++faces[component[f]];
  const std::size_t largest = *std::max_element(faces.begin(), faces.end());
  const std::size_t total = surface.number_of_faces();
  if (double(total - largest) > options.max_dropped_fraction * double(total)) return 0;
  dropped_faces = total - largest;
  return PMP::keep_largest_connected_components(surface, 1);
}

/// The repaired surface (garbage collected) as a TriangleMesh, its vertices in the order of the
/// first input vertex at their position (so an untouched mesh keeps its numbering), and the
/// input -> repaired map.
void read_back(const Surface& surface, const TriangleMesh& input, TriangleMesh& mesh,
               std::vector<int>& vertex_map) {
  auto key = [](const Vec3& p) { return std::array<double, 3>{p.x(), p.y(), p.z()}; };
  std::map<std::array<double, 3>, int> first_input;
  for (int v = input.num_vertices() - 1; v >= 0; --v) first_input[key(input.positions[v])] = v;
  const int n = static_cast<int>(surface.number_of_vertices());
  std::vector<std::pair<int, int>> rank(n);  // (first input vertex there, surface index)
  for (int v = 0; v < n; ++v) {
    const SoupPoint& p = surface.point(Surface::Vertex_index(v));
    const auto it = first_input.find({p.x(), p.y(), p.z()});
    rank[v] = {it == first_input.end() ? input.num_vertices() : it->second, v};
  }
  std::sort(rank.begin(), rank.end());
  std::vector<int> index(n);
  mesh = {};
  for (const auto& [first, v] : rank) {
    index[v] = mesh.num_vertices();
    const SoupPoint& p = surface.point(Surface::Vertex_index(v));
    mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (Surface::Face_index f : surface.faces()) {
    Face face;
    int i = 0;
    for (Surface::Vertex_index v : surface.vertices_around_face(surface.halfedge(f)))
      face[i++] = index[static_cast<int>(v)];
    mesh.faces.push_back(face);
  }
  std::map<std::array<double, 3>, int> repaired;
  for (int v = mesh.num_vertices() - 1; v >= 0; --v) repaired[key(mesh.positions[v])] = v;
  vertex_map.assign(input.num_vertices(), -1);
  for (int v = 0; v < input.num_vertices(); ++v)
    if (const auto it = repaired.find(key(input.positions[v])); it != repaired.end())
      vertex_map[v] = it->second;
}

/// The soup steps: duplicated points, repeated corners, duplicate faces, unused points,
/// orientation.
void repair_soup(Soup& soup, RepairReport& report) {
  const std::size_t merged =
      PMP::merge_duplicate_points_in_polygon_soup(soup.points, soup.polygons);
  note(report, "duplicate_vertices", merged,
       "merged " + plural(merged, "duplicated vertex", "duplicated vertices"));
  const std::size_t repeated = remove_repeated_corner_faces(soup);
  note(report, "degenerate_faces", repeated,
       "removed " + plural(repeated, "face", "faces") + " repeating a vertex");
  const std::size_t twice =
      PMP::merge_duplicate_polygons_in_polygon_soup(soup.points, soup.polygons);
  note(report, "duplicate_faces", twice,
       "removed " + plural(twice, "duplicate face", "duplicate faces"));
  const std::size_t unused =
      PMP::remove_isolated_points_in_polygon_soup(soup.points, soup.polygons);
  note(report, "isolated_vertices", unused,
       "removed " + plural(unused, "isolated vertex", "isolated vertices"));
  const std::size_t points = soup.points.size();
  const std::size_t flipped = orient(soup);
  note(report, "orientation", flipped,
       "turned " + plural(flipped, "face", "faces") + " to agree with their neighbours");
  const std::size_t split = soup.points.size() - points;  // orienting splits pinched points
  note(report, "pinched_vertices", split,
       "split " + plural(split, "vertex", "vertices") + " where the surface is pinched");
}

}  // namespace

RepairReport repair_mesh(TriangleMesh& mesh, const RepairOptions& options) {
  RepairReport report;
  report.vertex_map.resize(mesh.num_vertices());
  std::iota(report.vertex_map.begin(), report.vertex_map.end(), 0);
  if (!can_repair(mesh) || mesh.faces.empty()) return report;
  // A valid mesh can only need its coincident vertices merged: say so at the cost of a sort
  // instead of CGAL's soup orientation (1-2 s for 100k vertices).
  if (!mesh_problem(mesh) && !has_coincident_vertices(mesh)) return report;
  Soup soup;
  for (const Vec3& p : mesh.positions) soup.points.emplace_back(p.x(), p.y(), p.z());
  for (const Face& f : mesh.faces)
    soup.polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  repair_soup(soup, report);
  Surface surface;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, surface);
  std::vector<Surface::Face_index> flat;
  PMP::degenerate_faces(surface, std::back_inserter(flat));
  if (!flat.empty()) PMP::remove_degenerate_faces(surface);
  note(report, "zero_area_faces", flat.size(),
       "removed " + plural(flat.size(), "zero-area face", "zero-area faces"));
  std::size_t dropped_faces = 0;
  const std::size_t dropped = drop_small_components(surface, options, dropped_faces);
  note(report, "small_components", dropped,
       "removed " + plural(dropped, "small extra component", "small extra components") + " (" +
           plural(dropped_faces, "face", "faces") + ")");
  PMP::remove_isolated_vertices(surface);     // left by the two steps above, part of them
  if (report.repairs.empty()) return report;  // untouched: keep the mesh exactly as read
  surface.collect_garbage();
  const TriangleMesh input = mesh;
  read_back(surface, input, mesh, report.vertex_map);
  return report;
}

std::vector<int> small_holes_to_fill(const TriangleMesh& mesh,
                                     const std::vector<std::vector<int>>& loops, int loops_to_keep,
                                     const RepairOptions& options) {
  if (loops_to_keep < 0 || static_cast<int>(loops.size()) <= loops_to_keep) return {};
  std::vector<int> order(loops.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return loops[a].size() < loops[b].size(); });
  order.resize(loops.size() - loops_to_keep);  // the shortest ones
  for (int loop : order)
    if (double(loops[loop].size()) > options.max_hole_fraction * mesh.num_vertices()) return {};
  std::sort(order.begin(), order.end());
  return order;
}

void fill_holes(TriangleMesh& mesh, const std::vector<std::vector<int>>& loops,
                const std::vector<int>& holes, RepairReport& report) {
  Surface surface;
  for (const Vec3& p : mesh.positions) surface.add_vertex(SoupPoint(p.x(), p.y(), p.z()));
  for (const Face& f : mesh.faces)
    surface.add_face(Surface::Vertex_index(f[0]), Surface::Vertex_index(f[1]),
                     Surface::Vertex_index(f[2]));
  std::size_t added = 0;
  for (int hole : holes) {
    // A loop steps along its faces' half-edges, so the border half-edge runs the other way.
    const std::vector<int>& loop = loops[hole];
    const Surface::Halfedge_index border =
        surface.halfedge(Surface::Vertex_index(loop[1]), Surface::Vertex_index(loop[0]));
    std::vector<Surface::Face_index> patch;
    PMP::triangulate_hole(surface, border, std::back_inserter(patch));
    added += patch.size();
    for (Surface::Face_index f : patch) {  // the file's faces stay as they are
      Face face;
      int i = 0;
      for (Surface::Vertex_index v : surface.vertices_around_face(surface.halfedge(f)))
        face[i++] = static_cast<int>(v);
      mesh.faces.push_back(face);
    }
  }
  note(report, "holes", holes.size(),
       "filled " + plural(holes.size(), "small hole", "small holes") + " (" +
           plural(added, "new face", "new faces") + ") to match the other mesh");
}

}  // namespace metamorph
