#include "pipeline/genus_disk.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// Corners at the copies of the base (and of the arcs' ends); every side vertex gets its path's
/// parameter, walked the way the side walks the path, so the two copies of a loop or arc vertex
/// have s and exactly 1 - s.
Outcome<BoundaryLayout> disk_boundary(const DiskCut& system,
                                      const std::vector<std::vector<double>>& params,
                                      const std::filesystem::path& file) {
  const TriangleMesh& disk = system.disk.mesh;
  const MeshTopology topology = analyze_topology(disk);
  BoundaryLayout layout = make_boundary_layout(disk, topology.boundary_loops[0], system.corners);
  std::vector<std::unordered_map<int, int>> index(system.paths.size());
  for (std::size_t j = 0; j < system.paths.size(); ++j)
    for (std::size_t i = 1; i + 1 < system.paths[j].size(); ++i)
      index[j][system.paths[j][i]] = static_cast<int>(i);
  for (int v : layout.loop) {
    if (layout.corner_index_of[v] >= 0) continue;
    const auto [j, direction] = system.word[layout.side_of[v]];
    const auto it = index[j].find(system.disk.original[v]);
    if (it == index[j].end()) throw InternalError("a disk side does not follow its loop");
    layout.param_of[v] = direction > 0 ? params[j][it->second] : 1.0 - params[j][it->second];
  }
  if (find_dividing_edge(disk, layout))
    return Failure{file, "the cut disk has an interior edge joining two vertices of one side"};
  return layout;
}

}  // namespace

Outcome<CutSurface> cut_of(const TriangleMesh& mesh, DiskCut system,
                           const std::filesystem::path& file) {
  CutSurface cut;
  cut.system = std::move(system);
  for (const auto& path : cut.system.paths) {
    Outcome<std::vector<double>> params = path_params(mesh, path, file);
    if (!params.ok()) return params.failure();
    cut.params.push_back(std::move(*params));
  }
  Outcome<BoundaryLayout> layout = disk_boundary(cut.system, cut.params, file);
  if (!layout.ok()) return layout.failure();
  cut.layout = std::move(*layout);
  return cut;
}

namespace {

/// The copies of every path vertex in the disk: [path][vertex index in the path] ->
/// {copy on the forward side, copy on the backward side (-1 on a rim)}.
std::vector<std::vector<std::array<int, 2>>> loop_copies(const CutSurface& cut) {
  const DiskCut& system = cut.system;
  std::vector<std::vector<std::array<int, 2>>> copies(system.paths.size());
  std::vector<std::unordered_map<int, int>> index(system.paths.size());
  for (std::size_t j = 0; j < system.paths.size(); ++j) {
    copies[j].assign(system.paths[j].size(), {-1, -1});
    for (std::size_t i = 1; i + 1 < system.paths[j].size(); ++i)
      index[j][system.paths[j][i]] = static_cast<int>(i);
  }
  for (int v : cut.layout.loop) {
    if (cut.layout.corner_index_of[v] >= 0) continue;
    const auto [j, direction] = system.word[cut.layout.side_of[v]];
    copies[j][index[j].at(system.disk.original[v])][direction > 0 ? 0 : 1] = v;
  }
  return copies;
}

/// VertexMatching() along the loops (and arcs and rims), once per path for both of its sides: a
/// source and a target loop vertex are matched when they are mutual nearest neighbours by loop
/// parameter and moving both copies of the source vertex keeps the source embedding fold-over free
/// (exact).
void match_loop_vertices(PatchPair& patch, const CutSurface& source, const CutSurface& target) {
  const auto source_copies = loop_copies(source), target_copies = loop_copies(target);
  const VertexFaces around = vertex_faces(patch.source_mesh);
  std::vector<Point2>& pos = patch.matching.snapped_source;
  auto folds_around = [&](int v) {
    for (int f = around.offsets[v]; f < around.offsets[v + 1]; ++f) {
      const Face& face = patch.source_mesh.faces[around.faces[f]];
      if (orient2d(pos[face[0]], pos[face[1]], pos[face[2]]) <= 0) return true;
    }
    return false;
  };
  for (std::size_t j = 0; j < source.params.size(); ++j) {
    const auto& ss = source.params[j];
    const auto& ts = target.params[j];
    auto nearest = [](const std::vector<double>& params, double x) {
      const auto it = std::lower_bound(params.begin() + 1, params.end() - 1, x);
      int best = -1;
      for (auto c : {it - 1, it}) {
        const int i = static_cast<int>(c - params.begin());
        if (i < 1 || i > static_cast<int>(params.size()) - 2) continue;
        if (best < 0 || std::abs(params[i] - x) < std::abs(params[best] - x)) best = i;
      }
      return best;
    };
    std::vector<std::array<double, 3>> candidates;  // distance, source index, target index
    for (int i = 1; i + 1 < static_cast<int>(ss.size()); ++i) {
      const int k = nearest(ts, ss[i]);
      if (k >= 0 && nearest(ss, ts[k]) == i)
        candidates.push_back({std::abs(ss[i] - ts[k]), 1.0 * i, 1.0 * k});
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& c : candidates) {
      const auto ls = source_copies[j][static_cast<int>(c[1])];
      const auto lt = target_copies[j][static_cast<int>(c[2])];
      const int sides = ls[1] >= 0 ? 2 : 1;  // a rim is walked once
      const std::array<Point2, 2> old{pos[ls[0]], pos[ls[sides - 1]]};
      for (int side = 0; side < sides; ++side)
        pos[ls[side]] = patch.target_embedding.positions[lt[side]];
      if (folds_around(ls[0]) || folds_around(ls[sides - 1])) {
        pos[ls[0]] = old[0], pos[ls[sides - 1]] = old[1];
        continue;
      }
      for (int side = 0; side < sides; ++side) {
        patch.matching.source_to_target[ls[side]] = lt[side];
        patch.matching.target_to_source[lt[side]] = ls[side];
        ++patch.matching.matched;
      }
    }
  }
}

}  // namespace

InputMesh refined(const InputMesh& input, TriangleMesh mesh) {
  InputMesh copy;
  copy.file = input.file;
  copy.topology = analyze_topology(mesh);
  copy.mesh = std::move(mesh);
  return copy;
}

Status one_disk(SurfacePair& out, const InputMesh& source, const InputMesh& target, TriangleMesh sm,
                TriangleMesh tm, const CutSurface& s, const CutSurface& t, VertexPair base,
                const ClosedLayoutOptions& options) {
  out.source = refined(source, std::move(sm));
  out.target = refined(target, std::move(tm));
  out.unrefined_source = source.mesh;
  out.unrefined_target = target.mesh;
  PatchLayout& layout = out.layout;
  // Features: the base, then per hole its arc's end; layout edges: the loops (base to base),
  // the arcs (base to their end) and the rims (end to end).
  layout.features = {base};
  const DiskCut &sc = s.system, &tc = t.system;
  const int loops = static_cast<int>(sc.paths.size()) - 2 * sc.holes;
  for (int l = 0; l < sc.holes; ++l)
    layout.features.push_back({sc.paths[loops + l].back(), tc.paths[loops + l].back()});
  for (int j = 0; j < static_cast<int>(sc.paths.size()); ++j) {
    const int end = j < loops ? 0 : 1 + (j - loops) % sc.holes;  // feature at the path's end
    layout.edges.push_back({j < loops + sc.holes ? 0 : end, end});
    layout.source_paths.push_back(sc.paths[j]);
    layout.target_paths.push_back(tc.paths[j]);
  }
  layout.patches = {{0, 0, 0}};
  layout.source_face_patch.assign(out.source.mesh.num_faces(), 0);
  layout.target_face_patch.assign(out.target.mesh.num_faces(), 0);
  layout.source_steiner_vertices = out.source.mesh.num_vertices() - source.mesh.num_vertices();
  layout.target_steiner_vertices = out.target.mesh.num_vertices() - target.mesh.num_vertices();
  out.source_side_params = s.params;
  out.target_side_params = t.params;

  const auto embed_start = std::chrono::steady_clock::now();
  out.domain = DiskDomain(static_cast<int>(s.system.corners.size()));
  PatchPair& patch = out.patches.emplace_back();
  patch.source_mesh = s.system.disk.mesh;
  patch.target_mesh = t.system.disk.mesh;
  patch.source_vertex = s.system.disk.original;
  patch.target_vertex = t.system.disk.original;
  patch.source_layout = s.layout;
  patch.target_layout = t.layout;
  std::array<Status, 2> failed;
  parallel_for(2, options.threads, [&](std::size_t side) {
    const bool src = side == 0;
    Outcome<Embedding> e = embed_disk(src ? patch.source_mesh : patch.target_mesh,
                                      src ? patch.source_layout : patch.target_layout, out.domain,
                                      src ? source.file : target.file);
    if (!e.ok())
      failed[side] = e.failure();
    else
      (src ? patch.source_embedding : patch.target_embedding) = std::move(*e);
  });
  for (const Status& f : failed)
    if (f) return f;
  patch.matching =
      match_vertices({&patch.source_mesh, &patch.source_layout, patch.source_embedding.positions},
                     {&patch.target_mesh, &patch.target_layout, patch.target_embedding.positions},
                     {.match_sides = false, .forced = {}});
  match_loop_vertices(patch, s, t);
  out.embed_seconds = seconds_since(embed_start);
  return std::nullopt;
}

}  // namespace metamorph
