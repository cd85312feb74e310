#include "layout/genus_layout.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

#include "core/errors.h"
#include "mesh/edge_path_search.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// The two feature positions of a loop (indices into it, 1 .. size - 2): the vertices nearest
/// a third and two thirds of its length, distinct.
/// \pre the loop has at least two vertices besides its base (size >= 4)
std::array<int, 2> loop_feature_positions(const TriangleMesh& mesh, const std::vector<int>& loop) {
  const int n = static_cast<int>(loop.size());
  std::vector<double> arc{0.0};
  for (int i = 0; i + 1 < n; ++i)
    arc.push_back(arc.back() + (mesh.positions[loop[i + 1]] - mesh.positions[loop[i]]).norm());
  auto nearest = [&](double goal, int lo, int hi) {
    int best = lo;
    for (int i = lo; i <= hi; ++i)
      if (std::abs(arc[i] - goal) < std::abs(arc[best] - goal)) best = i;
    return best;
  };
  const int first = nearest(arc.back() / 3.0, 1, n - 3);
  return {first, nearest(2.0 * arc.back() / 3.0, first + 1, n - 2)};
}

/// A disk closed by a fan of faces around a cone (appended after the disk's vertices), with
/// its boundary features: the copies of the base and of the loop features, in boundary order
/// from corner 0, each with its label (0 for the base, 1 + 2 j + q for feature q of loop j).
struct CappedDisk {
  TriangleMesh mesh;
  int disk_vertices = 0;  ///< the cone's id
  std::vector<int> boundary_features;
  std::vector<int> labels;
  std::vector<std::vector<int>> arcs;  ///< the boundary from each feature to the next
};

Outcome<CappedDisk> cap_disk(const TriangleMesh& mesh, const LoopSystem& system,
                             const std::filesystem::path& file) {
  for (const std::vector<int>& loop : system.loops)
    if (loop.size() < 4)
      return Failure{file, "a cut loop has fewer than two vertices besides its base"};
  const CutMesh& disk = system.disk;
  CappedDisk out;
  out.mesh = disk.mesh;
  out.disk_vertices = disk.mesh.num_vertices();
  std::unordered_map<int, int> label_of;  // mesh vertex -> label
  label_of[system.base] = 0;
  for (int j = 0; j < static_cast<int>(system.loops.size()); ++j) {
    const auto at = loop_feature_positions(mesh, system.loops[j]);
    for (int q = 0; q < 2; ++q) label_of[system.loops[j][at[q]]] = 1 + 2 * j + q;
  }
  std::vector<int> boundary = analyze_topology(disk.mesh).boundary_loops.at(0);
  std::rotate(boundary.begin(), std::find(boundary.begin(), boundary.end(), system.corners[0]),
              boundary.end());
  const int n = static_cast<int>(boundary.size());
  Vec3 centroid = Vec3::Zero();
  for (int v : boundary) centroid += disk.mesh.positions[v];
  out.mesh.positions.push_back(centroid / n);
  // A boundary runs along its faces' directed edges, so the cap face of a -> b is (b, a, cone).
  for (int i = 0; i < n; ++i)
    out.mesh.faces.push_back({boundary[(i + 1) % n], boundary[i], out.disk_vertices});
  for (int i = 0; i < n; ++i)
    if (const auto it = label_of.find(disk.original[boundary[i]]); it != label_of.end()) {
      if (!out.arcs.empty()) out.arcs.back().push_back(boundary[i]);
      out.boundary_features.push_back(boundary[i]);
      out.labels.push_back(it->second);
      out.arcs.push_back({boundary[i]});
    } else {
      out.arcs.back().push_back(boundary[i]);
    }
  out.arcs.back().push_back(boundary[0]);
  return out;
}

/// Dijkstra along the edges of `mesh` (3D lengths) from `source`.
std::vector<double> distances_from(const TriangleMesh& mesh,
                                   const std::vector<std::vector<int>>& adjacent, int source) {
  EdgePathSearch search(mesh.num_vertices());
  search.start(source);
  search.run(
      [&](int u) -> const std::vector<int>& { return adjacent[u]; },
      [&](int u, int v, double du) { return du + (mesh.positions[u] - mesh.positions[v]).norm(); },
      kNoBound, kNeverStop);
  return std::move(search.distances());
}

/// Per boundary feature of the disk (a copy of the base or of a loop feature), an inside
/// vertex beside it: within half the shorter of its two boundary arcs from it, the one most
/// rings away from the boundary (-1 where there is none). The base is a corner 4g times and
/// already joined to every loop feature, and every loop feature is a corner twice: without
/// inside corners of their own beside them, the faces along the boundary soon have only
/// corners that are joined already on the glued surface, which no diagonal can split. Both
/// meshes choose their own, beside the same boundary feature.
std::vector<int> inside_neighbours(const CappedDisk& capped, const TriangleMesh& disk) {
  const std::vector<std::vector<int>> adjacent = vertex_neighbours(disk);
  std::vector<int> rings(disk.num_vertices(), -1), queue;  // rings from the boundary
  for (const auto& arc : capped.arcs)
    for (int v : arc) rings[v] = 0, queue.push_back(v);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int v : adjacent[queue[q]])
      if (rings[v] < 0) rings[v] = rings[queue[q]] + 1, queue.push_back(v);
  auto length = [&](const std::vector<int>& arc) {
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < arc.size(); ++i)
      sum += (disk.positions[arc[i + 1]] - disk.positions[arc[i]]).norm();
    return sum;
  };
  const std::size_t n = capped.boundary_features.size();
  std::vector<int> out;
  for (std::size_t c = 0; c < n; ++c) {
    const double reach =
        0.5 * std::min(length(capped.arcs[(c + n - 1) % n]), length(capped.arcs[c]));
    const std::vector<double> d = distances_from(disk, adjacent, capped.boundary_features[c]);
    int best = -1;
    for (int v = 0; v < disk.num_vertices(); ++v)
      if (rings[v] > 0 && d[v] <= reach &&
          (best < 0 || rings[v] > rings[best] || (rings[v] == rings[best] && d[v] > d[best])))
        best = v;
    out.push_back(best);
  }
  return out;
}

/// The genus-g mesh glued back from the refined capped disk: the disk's vertices by their
/// originals, its Steiner vertices appended to `mesh`, every face off the cap in order.
/// Returns the capped disk's vertex -> mesh vertex (-1 for the cone) and fills `face_of`
/// (capped face -> mesh face, -1 for the cap).
std::vector<int> glue(TriangleMesh& mesh, const CappedDisk& capped, const TriangleMesh& refined,
                      const std::vector<int>& original, std::vector<int>& face_of) {
  std::vector<int> vertex_of(refined.num_vertices(), -1);
  for (int v = 0; v < capped.disk_vertices; ++v) vertex_of[v] = original[v];
  for (int v = capped.disk_vertices + 1; v < refined.num_vertices(); ++v) {
    vertex_of[v] = mesh.num_vertices();
    mesh.positions.push_back(refined.positions[v]);
  }
  mesh.faces.clear();
  face_of.assign(refined.num_faces(), -1);
  for (int f = 0; f < refined.num_faces(); ++f) {
    const Face& face = refined.faces[f];
    if (std::count(face.begin(), face.end(), capped.disk_vertices)) continue;
    face_of[f] = mesh.num_faces();
    mesh.faces.push_back({vertex_of[face[0]], vertex_of[face[1]], vertex_of[face[2]]});
  }
  return vertex_of;
}

/// Both meshes' halves of the layout on the capped disks, glued into the genus-g layout.
struct SphereLayout {
  PatchLayout layout;
  std::vector<int> feature_class;  ///< per sphere feature: its glued feature (-1: the cone)
};

PatchLayout glue_layout(const SphereLayout& sphere, const std::vector<VertexPair>& features,
                        const std::array<std::vector<int>, 2>& vertex_of,
                        const std::array<std::vector<int>, 2>& face_of,
                        const std::array<int, 2>& face_counts) {
  const PatchLayout& in = sphere.layout;
  const std::vector<int>& cls = sphere.feature_class;
  PatchLayout out;
  out.features = features;
  std::unordered_map<std::uint64_t, int> edge_of;
  auto mapped = [&](const std::vector<int>& path, int side) {
    std::vector<int> p;
    for (int v : path) p.push_back(vertex_of[side][v]);
    return p;
  };
  for (std::size_t e = 0; e < in.edges.size(); ++e) {
    const int a = cls[in.edges[e][0]], b = cls[in.edges[e][1]];
    if (a < 0 || b < 0) continue;  // a spoke of the cap
    std::vector<int> sp = mapped(in.source_paths[e], 0), tp = mapped(in.target_paths[e], 1);
    const auto [it, fresh] =
        edge_of.insert({undirected_edge_key(a, b), static_cast<int>(out.edges.size())});
    if (!fresh) {  // the other copy of a loop arc: the same vertices
      const bool same = out.edges[it->second][0] == a;
      if (!same) std::reverse(sp.begin(), sp.end()), std::reverse(tp.begin(), tp.end());
      if (sp != out.source_paths[it->second] || tp != out.target_paths[it->second])
        throw InternalError("two layout paths join the same two features of the glued surface");
      continue;
    }
    out.edges.push_back({a, b});
    out.source_paths.push_back(std::move(sp));
    out.target_paths.push_back(std::move(tp));
  }
  std::vector<int> patch_of(in.patches.size(), -1);
  for (std::size_t p = 0; p < in.patches.size(); ++p) {
    const auto& t = in.patches[p];
    if (cls[t[0]] < 0 || cls[t[1]] < 0 || cls[t[2]] < 0) continue;
    patch_of[p] = static_cast<int>(out.patches.size());
    out.patches.push_back({cls[t[0]], cls[t[1]], cls[t[2]]});
  }
  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& labels = side == 0 ? in.source_face_patch : in.target_face_patch;
    std::vector<int>& face_patch = side == 0 ? out.source_face_patch : out.target_face_patch;
    face_patch.assign(face_counts[side], -1);
    for (std::size_t f = 0; f < labels.size(); ++f)
      if (face_of[side][f] >= 0) face_patch[face_of[side][f]] = patch_of[labels[f]];
    if (std::count(face_patch.begin(), face_patch.end(), -1))
      throw InternalError("a face of the cut disk is in a cap patch");
  }
  if (out.edges.size() != 3 * out.patches.size() / 2)
    throw InternalError("the glued layout is not a closed triangulation");
  return out;
}

}  // namespace

namespace {

/// The sphere's features on the two capped disks (the cone, the boundary features, the
/// `inside` pairs, then with `with_sectors` a corner beside every boundary feature where both
/// meshes have a free one), their classes into `sphere.feature_class`, and per class the
/// vertex pair of the glued surface into `glued`.
std::vector<VertexPair> sphere_features(const GenusLayoutSide& source,
                                        const GenusLayoutSide& target,
                                        const std::array<CappedDisk, 2>& capped,
                                        const std::vector<VertexPair>& inside, bool with_sectors,
                                        SphereLayout& sphere, std::vector<VertexPair>& glued) {
  const std::array<const GenusLayoutSide*, 2> sides{&source, &target};
  std::vector<VertexPair> features{{capped[0].disk_vertices, capped[1].disk_vertices}};
  sphere.feature_class.push_back(-1);
  glued.assign(1 + 2 * source.system->loops.size(), {});
  for (std::size_t i = 0; i < capped[0].labels.size(); ++i) {
    const int s = capped[0].boundary_features[i], t = capped[1].boundary_features[i];
    features.push_back({s, t});
    sphere.feature_class.push_back(capped[0].labels[i]);
    glued[capped[0].labels[i]] = {source.system->disk.original[s], target.system->disk.original[t]};
  }
  std::array<std::unordered_map<int, int>, 2> copy_of;  // mesh vertex -> its disk copy
  for (int s = 0; s < 2; ++s)
    for (int v = 0; v < capped[s].disk_vertices; ++v)
      copy_of[s][sides[s]->system->disk.original[v]] = v;
  for (const VertexPair& p : inside) {
    sphere.feature_class.push_back(static_cast<int>(glued.size()));
    features.push_back({copy_of[0].at(p.source), copy_of[1].at(p.target)});
    glued.push_back(p);
  }
  if (!with_sectors) return features;
  const std::vector<int> ss = inside_neighbours(capped[0], source.system->disk.mesh);
  const std::vector<int> ts = inside_neighbours(capped[1], target.system->disk.mesh);
  std::array<std::vector<char>, 2> used;
  for (int s = 0; s < 2; ++s) {
    used[s].assign(capped[s].disk_vertices, 0);
    for (std::size_t f = 1; f < features.size(); ++f)
      used[s][s == 0 ? features[f].source : features[f].target] = 1;
  }
  for (std::size_t c = 0; c < ss.size(); ++c) {
    if (ss[c] < 0 || ts[c] < 0 || used[0][ss[c]] || used[1][ts[c]]) continue;
    used[0][ss[c]] = used[1][ts[c]] = 1;
    sphere.feature_class.push_back(static_cast<int>(glued.size()));
    features.push_back({ss[c], ts[c]});
    glued.push_back({source.system->disk.original[ss[c]], target.system->disk.original[ts[c]]});
  }
  return features;
}

/// The sphere layout's options: no path joins copies of one feature, and the cap's spokes and
/// the boundary arcs are seeded.
PatchLayoutOptions sphere_options(const std::array<CappedDisk, 2>& capped,
                                  const std::vector<int>& feature_class,
                                  const std::filesystem::path& pairs_file) {
  PatchLayoutOptions options;
  options.pairs_file = pairs_file;
  options.feature_class = feature_class;
  options.feature_class[0] = -1;
  for (std::size_t i = 0; i < capped[0].labels.size(); ++i) {
    options.seed_paths.push_back({0,
                                  static_cast<int>(i) + 1,
                                  {capped[0].disk_vertices, capped[0].boundary_features[i]},
                                  {capped[1].disk_vertices, capped[1].boundary_features[i]}});
    const int next = 1 + static_cast<int>((i + 1) % capped[0].labels.size());
    options.seed_paths.push_back(
        {static_cast<int>(i) + 1, next, capped[0].arcs[i], capped[1].arcs[i]});
  }
  return options;
}

}  // namespace

Outcome<PatchLayout> build_genus_layout(const GenusLayoutSide& source,
                                        const GenusLayoutSide& target,
                                        const std::vector<VertexPair>& inside, bool with_sectors,
                                        const std::filesystem::path& pairs_file) {
  const std::array<const GenusLayoutSide*, 2> sides{&source, &target};
  std::array<CappedDisk, 2> capped;
  for (int s = 0; s < 2; ++s) {
    Outcome<CappedDisk> c = cap_disk(*sides[s]->mesh, *sides[s]->system, sides[s]->file);
    if (!c.ok()) return c.failure();
    capped[s] = std::move(*c);
  }
  if (capped[0].labels != capped[1].labels)
    throw InternalError("the two disks' boundaries have different features");
  SphereLayout sphere;
  std::vector<VertexPair> glued;
  const std::vector<VertexPair> features =
      sphere_features(source, target, capped, inside, with_sectors, sphere, glued);
  std::array<TriangleMesh, 2> refined{capped[0].mesh, capped[1].mesh};
  Outcome<PatchLayout> layout =
      try_patch_layout({&refined[0], source.file}, {&refined[1], target.file}, features,
                       sphere_options(capped, sphere.feature_class, pairs_file));
  if (!layout.ok()) return layout.failure();
  sphere.layout = std::move(*layout);
  std::array<std::vector<int>, 2> vertex_of, face_of;
  for (int s = 0; s < 2; ++s) {
    vertex_of[s] =
        glue(*sides[s]->mesh, capped[s], refined[s], sides[s]->system->disk.original, face_of[s]);
    if (mesh_problem(*sides[s]->mesh))
      throw InternalError("the layout's refinement split a cut loop on one side only");
    const MeshTopology t = analyze_topology(*sides[s]->mesh);
    if (!t.boundary_loops.empty() ||
        2 * t.genus != static_cast<int>(sides[s]->system->loops.size()))
      throw InternalError("the layout's refinement split a cut loop on one side only");
  }
  PatchLayout out = glue_layout(sphere, glued, vertex_of, face_of,
                                {sides[0]->mesh->num_faces(), sides[1]->mesh->num_faces()});
  out.source_steiner_vertices = sphere.layout.source_steiner_vertices;
  out.target_steiner_vertices = sphere.layout.target_steiner_vertices;
  return out;
}

}  // namespace metamorph
