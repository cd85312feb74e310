#include "layout/hole_arcs.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "embedding/boundary_layout.h"
#include "mesh/edge_path_search.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// The arc of one hole on the cut surface: from a copy of the base with a label in `labels`
/// through interior vertices to a vertex of `rim` (never one edge straight from the copy: the
/// arc needs an inner vertex; with `end` >= 0, to that vertex of the rim). Vertices of the mesh,
/// base first; empty when there is none.
std::vector<int> hole_arc(const CutMesh& cut, const LoopSystem& system,
                          const std::vector<int>& labels, const std::vector<int>& rim, int end,
                          const std::vector<double>* factor, int& label) {
  const TriangleMesh& m = cut.mesh;
  const HalfEdges he = half_edges(m);
  const std::vector<char> boundary = boundary_vertices(m, he);
  std::vector<char> on_rim(m.num_vertices(), 0), start(m.num_vertices(), 0);
  std::vector<char> goal(*std::max_element(cut.original.begin(), cut.original.end()) + 1, 0);
  for (int v : rim) goal[v] = end < 0 || v == end;
  for (int v = 0; v < m.num_vertices(); ++v) on_rim[v] = goal[cut.original[v]];
  std::vector<int> label_of(m.num_vertices(), -2);
  EdgePathSearch search(m.num_vertices());
  for (const auto& [copy, l] : base_copies(cut, system))
    if (std::find(labels.begin(), labels.end(), l) != labels.end())
      search.start(copy), start[copy] = 1, label_of[copy] = l;
  const auto adj = vertex_neighbours(m);
  const int reached =
      search.run([&](int u) -> const std::vector<int>& { return adj[u]; },
                 [&](int u, int v, double d) {
                   if (on_rim[u] || (boundary[v] && !on_rim[v]) || (start[u] && on_rim[v]))
                     return EdgePathSearch::kUnreached;
                   double cost = (m.positions[u] - m.positions[v]).norm();
                   if (factor)
                     cost *= 1.0 + 0.5 * ((*factor)[cut.original[u]] + (*factor)[cut.original[v]]);
                   return d + cost;
                 },
                 kNoBound, [&](double, int v) { return on_rim[v] != 0; });
  if (reached < 0) return {};
  std::vector<int> arc = search.path_to(reached);
  label = label_of[arc.front()];
  for (int& v : arc) v = cut.original[v];
  return arc;
}

/// The disk's corners and word, walking its boundary from the copy of the base that the first
/// loop's first end bounds; false when a side follows no path (a bug) or the disk is not one.
bool read_word(DiskCut& out, const LoopSystem& system, const std::vector<int>& hole_ends) {
  const MeshTopology topology = analyze_topology(out.disk.mesh);
  if (topology.boundary_loops.size() != 1 || topology.genus != 0) return false;
  std::vector<int> boundary = topology.boundary_loops[0];
  const auto copies = base_copies(out.disk, system);
  const auto first = std::find_if(copies.begin(), copies.end(),
                                  [](const std::array<int, 2>& c) { return c[1] == 0; });
  if (first == copies.end()) return false;
  std::rotate(boundary.begin(), std::find(boundary.begin(), boundary.end(), (*first)[0]),
              boundary.end());
  const auto& orig = out.disk.original;
  auto is_corner = [&](int v) {
    return orig[v] == out.base ||
           std::find(hole_ends.begin(), hole_ends.end(), orig[v]) != hole_ends.end();
  };
  out.corners.clear();
  out.word.clear();
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    if (!is_corner(boundary[i])) continue;
    out.corners.push_back(boundary[i]);
    const int c = orig[boundary[i]], w = orig[boundary[(i + 1) % boundary.size()]];
    int found = 0;
    for (int j = 0; j < static_cast<int>(out.paths.size()); ++j) {
      const auto& p = out.paths[j];
      if (p.front() == c && p[1] == w)
        out.word.push_back({j, 1}), ++found;
      else if (out.glued[j] && p.back() == c && p[p.size() - 2] == w)
        out.word.push_back({j, -1}), ++found;
    }
    if (found != 1) return false;
  }
  return true;
}

}  // namespace

DiskCut loop_disk(const LoopSystem& system) {
  DiskCut out;
  out.disk = system.disk;
  out.base = system.base;
  out.paths = system.loops;
  out.glued.assign(system.loops.size(), 1);
  out.word = system.word;
  out.corners = system.corners;
  return out;
}

Outcome<DiskCut> cut_holes(TriangleMesh& mesh, const LoopSystem& system,
                           const std::vector<std::vector<int>>& rims, const HoleArcOptions& options,
                           const std::filesystem::path& file) {
  const int holes = static_cast<int>(rims.size());
  DiskCut out;
  out.base = system.base;
  out.holes = holes;
  out.paths = system.loops;
  out.glued.assign(system.loops.size(), 1);
  std::vector<int> all_labels;
  for (int e = 0; e < static_cast<int>(system.loops.size()) * 2; ++e) all_labels.push_back(e);
  std::vector<int> hole_ends;
  std::vector<std::vector<int>> rim_paths;
  for (int l = 0; l < holes; ++l) {
    const int hole = options.hole_of.empty() ? l : options.hole_of[l];
    const CutMesh cut = cut_along(mesh, out.paths);
    int label = -1;
    std::vector<double> factor;
    if (options.follow && l < static_cast<int>(options.images.size()) && !options.images[l].empty())
      factor = guide_factor(mesh, options.images[l]);
    const int end = l < static_cast<int>(options.ends.size()) ? options.ends[l] : -1;
    const std::vector<int> labels =
        options.follow ? std::vector<int>{options.follow->arc_labels[l]} : all_labels;
    std::vector<int> arc =
        hole_arc(cut, system, labels, rims[hole], end, factor.empty() ? nullptr : &factor, label);
    if (arc.size() < 3 && end >= 0)  // that rim vertex has no room: any of the rim
      arc =
          hole_arc(cut, system, labels, rims[hole], -1, factor.empty() ? nullptr : &factor, label);
    // A strip without inner vertices between two cuts (or a cut and a rim) in the way: split
    // the edges across such strips, a few rounds.
    for (int round = 0; arc.size() < 3 && round < 3; ++round) {
      if (split_edges(mesh, boundary_chords(cut_along(mesh, out.paths))) == 0) break;
      if (!factor.empty()) factor = guide_factor(mesh, options.images[l]);
      arc = hole_arc(cut_along(mesh, out.paths), system, labels, rims[hole], -1,
                     factor.empty() ? nullptr : &factor, label);
    }
    if (arc.size() < 3)
      return Failure{file, "no arc from vertex " + std::to_string(system.base) +
                               " reaches its boundary loop " + std::to_string(hole + 1) +
                               " between the cut loops"};
    out.paths.push_back(arc);
    out.glued.push_back(1);
    out.arc_labels.push_back(label);
    hole_ends.push_back(arc.back());
    std::vector<int> rim = rims[hole];
    std::rotate(rim.begin(), std::find(rim.begin(), rim.end(), arc.back()), rim.end());
    rim.push_back(rim.front());
    rim_paths.push_back(std::move(rim));
  }
  for (auto& rim : rim_paths) out.paths.push_back(std::move(rim)), out.glued.push_back(0);
  // An interior edge joining two vertices of one side would be laid along it by the convex
  // map: split such edges (their midpoints are inside) until there is none.
  for (int round = 0;; ++round) {
    out.disk = cut_along(mesh, out.paths);
    if (!read_word(out, system, hole_ends))
      throw InternalError("the arcs did not cut the holed surface into a disk");
    const BoundaryLayout layout = make_boundary_layout(
        out.disk.mesh, analyze_topology(out.disk.mesh).boundary_loops[0], out.corners);
    const auto dividing = find_dividing_edge(out.disk.mesh, layout);
    if (!dividing) break;
    if (round == 1000) return Failure{file, "the cut disk keeps an edge across one side"};
    split_edges(mesh, {{out.disk.original[(*dividing)[0]], out.disk.original[(*dividing)[1]]}});
  }
  if (options.follow && out.word != options.follow->word)
    return Failure{file,
                   "its handles and holes cannot be matched to the other mesh's (the cuts "
                   "give a different polygon)"};
  return out;
}

}  // namespace metamorph

namespace metamorph {

std::vector<char> cap_vertices(const TriangleMesh& open, int cones,
                               const std::vector<std::vector<int>>& rims, bool rings) {
  const int n = open.num_vertices();
  std::vector<char> blocked(n + cones, 0);
  for (int c = n; c < n + cones; ++c) blocked[c] = 1;
  for (const auto& rim : rims)
    for (int v : rim) blocked[v] = 1;
  // And the rims' neighbours: a loop beside a rim leaves no vertex between them for the arcs.
  if (!rings) return blocked;
  std::vector<char> ring = blocked;
  for (const auto& [a, b] : unique_edges(open))
    if (blocked[a] || blocked[b]) ring[a] = ring[b] = 1;
  return ring;
}

TriangleMesh uncap(const TriangleMesh& capped, int open_vertices, int cones, LoopSystem& system) {
  auto renumber = [&](int v) {
    if (v >= open_vertices && v < open_vertices + cones)
      throw InternalError("a loop passes through a cap");
    return v < open_vertices ? v : v - cones;
  };
  TriangleMesh out;
  for (int v = 0; v < capped.num_vertices(); ++v)
    if (v < open_vertices || v >= open_vertices + cones)
      out.positions.push_back(capped.positions[v]);
  for (const Face& f : capped.faces) {
    if (std::any_of(f.begin(), f.end(),
                    [&](int v) { return v >= open_vertices && v < open_vertices + cones; }))
      continue;
    out.faces.push_back({renumber(f[0]), renumber(f[1]), renumber(f[2])});
  }
  for (auto& loop : system.loops)
    for (int& v : loop) v = renumber(v);
  system.base = renumber(system.base);
  system.disk = {};
  return out;
}

}  // namespace metamorph
