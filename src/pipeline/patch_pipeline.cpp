#include "pipeline/patch_pipeline.h"

#include <algorithm>
#include <memory>
#include <numeric>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"
#include "embedding/patch_extraction.h"
#include "embedding/surface_map.h"
#include "matching/side_matching.h"
#include "mesh/mesh_topology.h"
#include "pipeline/conformal_sides.h"
#include "priority/operation_stamps.h"

namespace metamorph {
namespace {

/// Corner order of a patch along its boundary loop, rotated to start at its smallest feature.
std::vector<int> corner_order(const std::vector<int>& loop, const std::vector<int>& local_of,
                              const PatchLayout& layout, const std::array<int, 3>& features,
                              bool source) {
  std::vector<std::pair<int, int>> at;  // (loop position, feature)
  for (int f : features) {
    const int v = local_of[source ? layout.features[f].source : layout.features[f].target];
    const auto it = std::find(loop.begin(), loop.end(), v);
    if (v < 0 || it == loop.end()) throw InternalError("patch corner is not on the patch boundary");
    at.push_back({static_cast<int>(it - loop.begin()), f});
  }
  std::sort(at.begin(), at.end());
  std::vector<int> order;
  for (const auto& [pos, f] : at) order.push_back(f);
  std::rotate(order.begin(), std::min_element(order.begin(), order.end()), order.end());
  return order;
}

/// The patch side layout: corners at the features, side parameters from the shared paths; the
/// Failure when an interior edge joins two vertices of one side (no embedding could keep it).
/// \pre `loop` is the patch's only boundary loop
Outcome<BoundaryLayout> patch_boundary(const TriangleMesh& local, const std::vector<int>& loop,
                                       const std::vector<int>& local_of, const PatchLayout& layout,
                                       const std::vector<int>& corners, bool source,
                                       const std::vector<std::vector<double>>& params,
                                       const std::filesystem::path& file) {
  std::vector<int> corner_vertices;
  for (int f : corners)
    corner_vertices.push_back(
        local_of[source ? layout.features[f].source : layout.features[f].target]);
  BoundaryLayout bl = make_boundary_layout(local, loop, corner_vertices);
  const auto& paths = source ? layout.source_paths : layout.target_paths;
  for (int c = 0; c < 3; ++c) {
    const int fa = corners[c], fb = corners[(c + 1) % 3];
    int edge = -1;
    for (int e = 0; e < static_cast<int>(layout.edges.size()) && edge < 0; ++e)
      if ((layout.edges[e][0] == fa && layout.edges[e][1] == fb) ||
          (layout.edges[e][0] == fb && layout.edges[e][1] == fa))
        edge = e;
    if (edge < 0) throw InternalError("a patch side is not a layout edge");
    const bool forward = layout.edges[edge][0] == fa;
    const std::vector<int>& path = paths[edge];
    const std::size_t n = path.size();
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const int v = local_of[path[i]];
      if (v < 0 || bl.side_of[v] != c) throw InternalError("a patch side does not follow its path");
      // The neighbouring patch walks this side the other way: 1 - s is exact on the grid.
      bl.param_of[v] = forward ? params[edge][i] : 1.0 - params[edge][i];
    }
  }
  if (find_dividing_edge(local, bl))
    return Failure{file, "a patch has an interior edge joining two vertices of one side"};
  return bl;
}

/// The sides shared by two patches, for matching/side_matching.h.
void match_shared_sides(SurfacePair& pair) {
  const PatchLayout& layout = pair.layout;
  std::vector<SidePatch> patches;
  for (PatchPair& p : pair.patches)
    patches.push_back({&p.source_mesh, &p.source_vertex, &p.target_vertex, &p.source_layout,
                       &p.target_layout, &p.target_embedding.positions, &p.matching});
  std::vector<SharedSide> sides;
  for (std::size_t e = 0; e < layout.edges.size(); ++e) {
    std::vector<int> holders;  // the two patches holding this side
    const auto [fa, fb] = layout.edges[e];
    for (int p = 0; p < static_cast<int>(pair.patches.size()); ++p) {
      const auto& f = pair.patches[p].features;
      if (std::count(f.begin(), f.end(), fa) && std::count(f.begin(), f.end(), fb))
        holders.push_back(p);
    }
    if (holders.size() != 2) throw InternalError("a layout edge does not border two patches");
    sides.push_back({{holders[0], holders[1]},
                     &layout.source_paths[e],
                     &layout.target_paths[e],
                     &pair.source_side_params[e],
                     &pair.target_side_params[e]});
  }
  match_side_vertices(patches, sides);
}

/// A lone disk's Steiner vertices (dividing edges) are not the inputs' vertices, so they must
/// not raise the vertex count above m + n - k of the inputs: an unmatched source one is removed
/// first, before any insertion (it lies on the surface, so the removal hardly moves it). An
/// unmatched target one keeps its stamp: inserting it last fails, as the target's triangulation
/// near a split dividing edge has no valid form without it (docs/open-meshes.md, weak).
void keep_steiner_vertices_out_of_the_peak(std::vector<MorphVertex>& vertices, int steiner,
                                           int source_vertices) {
  for (int v = source_vertices - steiner; v < source_vertices; ++v)
    if (vertices[v].target_index < 0) vertices[v].removal = kEarliestStamp;
}

}  // namespace

Outcome<std::vector<double>> path_params(const TriangleMesh& mesh, const std::vector<int>& path,
                                         const std::filesystem::path& file) {
  std::vector<double> arc{0.0};
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    arc.push_back(arc.back() + (mesh.positions[path[i + 1]] - mesh.positions[path[i]]).norm());
  std::vector<double> params(path.size(), 0.0);
  params.back() = 1.0;
  double previous = 0.0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    double s = snap_side_param(arc[i] / arc.back());
    if (s <= previous) s = previous + kSideParamStep;
    if (s >= 1.0) return Failure{file, "a patch side is too short to parameterize"};
    params[i] = previous = s;
  }
  return params;
}

namespace {

/// Patch p of the layout cut out of both meshes, with its corners and side layouts.
/// \throw InternalError when the layout's patch is not a disk with the same corners on both
Status extract_patch_pair(SurfacePair& pair, int p,
                          const std::vector<std::vector<double>>& source_params,
                          const std::vector<std::vector<double>>& target_params) {
  const PatchLayout& layout = pair.layout;
  std::vector<int> source_local_of, target_local_of;
  PatchPair& patch = pair.patches[p];
  patch = PatchPair{};
  extract_patch(pair.source.mesh, layout.source_face_patch, p, patch.source_mesh,
                patch.source_vertex, source_local_of);
  extract_patch(pair.target.mesh, layout.target_face_patch, p, patch.target_mesh,
                patch.target_vertex, target_local_of);
  const MeshTopology st = analyze_topology(patch.source_mesh);
  const MeshTopology tt = analyze_topology(patch.target_mesh);
  if (st.boundary_loops.size() != 1 || tt.boundary_loops.size() != 1 || st.genus != 0 ||
      tt.genus != 0)
    throw InternalError("a layout patch is not a disk");
  const std::vector<int> corners =
      corner_order(st.boundary_loops[0], source_local_of, layout, layout.patches[p], true);
  if (corners !=
      corner_order(tt.boundary_loops[0], target_local_of, layout, layout.patches[p], false))
    throw InternalError("a patch has its corners in different orders on the two meshes");
  std::copy(corners.begin(), corners.end(), patch.features.begin());
  Outcome<BoundaryLayout> sl =
      patch_boundary(patch.source_mesh, st.boundary_loops[0], source_local_of, layout, corners,
                     true, source_params, pair.source.file);
  if (!sl.ok()) return sl.failure();
  Outcome<BoundaryLayout> tl =
      patch_boundary(patch.target_mesh, tt.boundary_loops[0], target_local_of, layout, corners,
                     false, target_params, pair.target.file);
  if (!tl.ok()) return tl.failure();
  patch.source_layout = std::move(*sl);
  patch.target_layout = std::move(*tl);
  return std::nullopt;
}

/// Every layout edge's side parameters (path_params) on the source, then the target, edge by
/// edge; or the first failure in that order.
Status side_params(const SurfacePair& pair, std::vector<std::vector<double>>& source_params,
                   std::vector<std::vector<double>>& target_params) {
  for (std::size_t e = 0; e < pair.layout.edges.size(); ++e)
    for (int side = 0; side < 2; ++side) {
      const InputMesh& mesh = side == 0 ? pair.source : pair.target;
      const auto& paths = side == 0 ? pair.layout.source_paths : pair.layout.target_paths;
      Outcome<std::vector<double>> params = path_params(mesh.mesh, paths[e], mesh.file);
      if (!params.ok()) return params.failure();
      (side == 0 ? source_params : target_params).push_back(std::move(*params));
    }
  return std::nullopt;
}

}  // namespace

Status embed_patches(SurfacePair& pair, int threads, const std::vector<int>& changed) {
  const PatchLayout& layout = pair.layout;
  std::vector<std::vector<double>> source_params, target_params;
  if (Status failed = side_params(pair, source_params, target_params)) return failed;
  const bool conformal =
      pair.side_parameterization == SideParameterization::conformal && !layout.edges.empty();
  std::vector<int> todo = changed;
  if (changed.empty()) {
    pair.patches.clear();
    todo.resize(layout.patches.size());
    std::iota(todo.begin(), todo.end(), 0);
  }
  pair.patches.resize(layout.patches.size());
  // Patches are independent here: extract them in parallel, then embed the two sides of all
  // of them, largest first (one patch of a layout can hold half of a big mesh). The failure
  // reported is the lowest patch's, whatever the timing.
  std::vector<Status> extracted(todo.size());
  parallel_for(todo.size(), threads, [&](std::size_t index) {
    extracted[index] = extract_patch_pair(pair, todo[index], source_params, target_params);
  });
  for (Status& failed : extracted)
    if (failed) return failed;
  if (conformal) {
    // The sides' parameters from the patches just cut out, then the patches cut out again
    // with them (the cut does not depend on the parameters; only their sides' layouts do).
    make_sides_conformal(pair, todo, threads, source_params, target_params);
    parallel_for(todo.size(), threads, [&](std::size_t index) {
      extracted[index] = extract_patch_pair(pair, todo[index], source_params, target_params);
    });
    for (Status& failed : extracted)
      if (failed) return failed;
  }
  std::vector<double> sizes;  // job 2k: source of patch todo[k], 2k + 1: its target
  for (int p : todo) {
    sizes.push_back(pair.patches[p].source_mesh.num_vertices());
    sizes.push_back(pair.patches[p].target_mesh.num_vertices());
  }
  std::vector<Status> embedded(sizes.size());
  parallel_for_largest_first(sizes, threads, [&](std::size_t job) {
    PatchPair& patch = pair.patches[todo[job / 2]];
    const bool source = job % 2 == 0;
    Outcome<Embedding> e =
        source ? embed_disk(patch.source_mesh, patch.source_layout, pair.domain, pair.source.file)
               : embed_disk(patch.target_mesh, patch.target_layout, pair.domain, pair.target.file);
    if (!e.ok())
      embedded[job] = e.failure();
    else
      (source ? patch.source_embedding : patch.target_embedding) = std::move(*e);
  });
  for (Status& failed : embedded)
    if (failed) return failed;
  pair.source_side_params = std::move(source_params);
  pair.target_side_params = std::move(target_params);
  return std::nullopt;
}

void relax_patch_maps(SurfacePair& pair, const MapRelaxationOptions& options, int threads) {
  if (!options.enabled) return;
  std::vector<double> sizes;
  for (const PatchPair& p : pair.patches)
    sizes.push_back(p.source_mesh.num_vertices() + p.target_mesh.num_vertices());
  const bool source = options.side != RelaxedSide::target;
  const bool target = options.side != RelaxedSide::source;
  parallel_for_largest_first(sizes, threads, [&](std::size_t index) {
    PatchPair& patch = pair.patches[index];
    // The aligned features stay: the source's sits exactly on its partner's domain point.
    std::vector<int> source_features, target_features;
    for (const auto& f : patch.inside_features) {
      source_features.push_back(f[0]);
      target_features.push_back(f[1]);
    }
    if (source)
      relax_embedding(patch.target_mesh, patch.target_embedding.positions, patch.source_mesh,
                      patch.source_layout, source_features, patch.source_embedding.positions,
                      options);
    if (target)
      relax_embedding(patch.source_mesh, patch.source_embedding.positions, patch.target_mesh,
                      patch.target_layout, target_features, patch.target_embedding.positions,
                      options);
  });
}

void match_patches(SurfacePair& pair, int threads) {
  // Sides shared by two patches are matched once for both (match_side_vertices); a lone disk's
  // sides belong to it alone.
  const bool shared_sides = !pair.layout.edges.empty();
  std::vector<double> sizes;
  for (const PatchPair& p : pair.patches)
    sizes.push_back(p.source_mesh.num_vertices() + p.target_mesh.num_vertices());
  parallel_for_largest_first(sizes, threads, [&](std::size_t index) {
    PatchPair& patch = pair.patches[index];
    patch.matching =
        match_vertices({&patch.source_mesh, &patch.source_layout, patch.source_embedding.positions},
                       {&patch.target_mesh, &patch.target_layout, patch.target_embedding.positions},
                       {.match_sides = !shared_sides, .forced = patch.inside_features});
  });
  if (shared_sides) match_shared_sides(pair);
}

namespace {

/// The global matching: every patch's interior matches, and the features.
struct GlobalMatching {
  std::vector<int> s2t, t2s;  ///< partner vertex or -1
};

GlobalMatching global_matching(const SurfacePair& pair) {
  GlobalMatching g{std::vector<int>(pair.source.mesh.num_vertices(), -1),
                   std::vector<int>(pair.target.mesh.num_vertices(), -1)};
  for (const PatchPair& patch : pair.patches)
    for (int l = 0; l < patch.source_mesh.num_vertices(); ++l)
      if (const int j = patch.matching.source_to_target[l]; j >= 0) {
        g.s2t[patch.source_vertex[l]] = patch.target_vertex[j];
        g.t2s[patch.target_vertex[j]] = patch.source_vertex[l];
      }
  return g;
}

std::vector<double> patch_sizes(const SurfacePair& pair) {
  std::vector<double> sizes;
  for (const PatchPair& patch : pair.patches)
    sizes.push_back(patch.source_mesh.num_vertices() + patch.target_mesh.num_vertices());
  return sizes;
}

/// Per patch, where each unmatched source vertex lands on the target and each unmatched target
/// vertex on the source, through the patch's reference maps (matched ones are left at zero:
/// their partner is a vertex). Built and evaluated in parallel, the patches being independent.
struct PartnerPositions {
  std::vector<std::vector<Vec3>> source, target;  ///< [patch][local vertex]
};

PartnerPositions partner_positions(const SurfacePair& pair, const GlobalMatching& g) {
  PartnerPositions out{std::vector<std::vector<Vec3>>(pair.patches.size()),
                       std::vector<std::vector<Vec3>>(pair.patches.size())};
  parallel_for_largest_first(patch_sizes(pair), 0, [&](std::size_t p) {
    const PatchPair& patch = pair.patches[p];
    const SurfaceMap source_map(patch.source_mesh, patch.matching.snapped_source);
    const SurfaceMap target_map(patch.target_mesh, patch.target_embedding.positions);
    out.source[p].assign(patch.source_mesh.num_vertices(), Vec3::Zero());
    for (int l = 0; l < patch.source_mesh.num_vertices(); ++l)
      if (g.s2t[patch.source_vertex[l]] < 0)
        out.source[p][l] = target_map.evaluate(patch.matching.snapped_source[l]);
    out.target[p].assign(patch.target_mesh.num_vertices(), Vec3::Zero());
    for (int l = 0; l < patch.target_mesh.num_vertices(); ++l)
      if (g.t2s[patch.target_vertex[l]] < 0)
        out.target[p][l] = source_map.evaluate(patch.target_embedding.positions[l]);
  });
  return out;
}

/// The morph's vertices: the source's (ids 0..m-1, with their partner or their point on the
/// target), then the unmatched target vertices; a vertex's partner position comes from its
/// first patch. Returns the global id of every target vertex.
std::vector<int> add_global_vertices(const SurfacePair& pair, const GlobalMatching& g,
                                     const PartnerPositions& partners,
                                     std::vector<MorphVertex>& vertices) {
  const TriangleMesh& sm = pair.source.mesh;
  const TriangleMesh& tm = pair.target.mesh;
  const int m = sm.num_vertices(), n = tm.num_vertices();
  vertices.resize(m);
  std::vector<char> placed(m, 0);
  std::vector<int> global_of_target(n, -1);
  for (int j = 0; j < n; ++j)
    if (g.t2s[j] >= 0) global_of_target[j] = g.t2s[j];
  for (int v = 0; v < m; ++v) {
    vertices[v].source = sm.positions[v];
    vertices[v].source_index = v;
    vertices[v].target_index = g.s2t[v];
    if (g.s2t[v] >= 0) vertices[v].target = tm.positions[g.s2t[v]];
  }
  vertices.reserve(m + n);
  for (std::size_t p = 0; p < pair.patches.size(); ++p) {
    const PatchPair& patch = pair.patches[p];
    for (int l = 0; l < patch.source_mesh.num_vertices(); ++l) {
      const int v = patch.source_vertex[l];
      if (g.s2t[v] >= 0 || placed[v]) continue;
      vertices[v].target = partners.source[p][l];
      placed[v] = 1;
    }
    for (int l = 0; l < patch.target_mesh.num_vertices(); ++l) {
      const int j = patch.target_vertex[l];
      if (global_of_target[j] >= 0) continue;
      MorphVertex mv;
      mv.target = tm.positions[j];
      mv.source = partners.target[p][l];
      mv.target_index = j;
      global_of_target[j] = static_cast<int>(vertices.size());
      vertices.push_back(mv);
    }
  }
  return global_of_target;
}

/// One patch's disk problem: its vertices in local ids (the source's, then the target's
/// unmatched ones), faces, and the global stamps of its edges.
void fill_patch_problem(const PatchPair& patch, const std::vector<MorphVertex>& vertices,
                        const std::vector<int>& global_of_target, const OperationStamps& stamps,
                        std::shared_ptr<const MotionPlan> motion, PatchMorph& pm) {
  MorphProblem& problem = pm.problem;
  problem.motion = std::move(motion);
  const int ms = patch.source_mesh.num_vertices(), nt = patch.target_mesh.num_vertices();
  problem.source_vertex_count = ms;
  problem.target_vertex_count = nt;
  problem.matched_vertices = patch.matching.matched;
  std::vector<int> local_of_target(nt, -1);
  for (int l = 0; l < ms; ++l) {
    MorphVertex mv = vertices[patch.source_vertex[l]];
    mv.domain = patch.matching.snapped_source[l];
    mv.source_index = l;
    mv.target_index = patch.matching.source_to_target[l];
    if (mv.target_index >= 0) local_of_target[mv.target_index] = l;
    problem.vertices.push_back(mv);
    pm.global_ids.push_back(patch.source_vertex[l]);
  }
  for (int l = 0; l < nt; ++l) {
    if (local_of_target[l] >= 0) continue;
    const int g = global_of_target[patch.target_vertex[l]];
    if (vertices[g].source_index >= 0)
      throw InternalError("a target vertex is matched outside its patch");
    MorphVertex mv = vertices[g];
    mv.domain = patch.target_embedding.positions[l];
    mv.target_index = l;
    local_of_target[l] = static_cast<int>(problem.vertices.size());
    problem.vertices.push_back(mv);
    pm.global_ids.push_back(g);
  }
  problem.source_faces = patch.source_mesh.faces;
  for (const Face& f : patch.target_mesh.faces)
    problem.target_faces.push_back(
        {local_of_target[f[0]], local_of_target[f[1]], local_of_target[f[2]]});
  const auto source_edges = unique_edges(patch.source_mesh);
  problem.source_edge_dissolve = EdgeTable(source_edges.size());
  for (const auto& [a, b] : source_edges)
    problem.source_edge_dissolve.set(
        a, b, stamps.source_dissolve.get(patch.source_vertex[a], patch.source_vertex[b], 0.0));
  const auto target_edges = unique_edges(patch.target_mesh);
  problem.target_edge_set = EdgeTable(target_edges.size());
  for (const auto& [a, b] : target_edges) {
    const int la = local_of_target[a], lb = local_of_target[b];
    const double s =
        stamps.target_creation.get(patch.target_vertex[a], patch.target_vertex[b], 0.0);
    problem.target_edges.push_back({la, lb});
    problem.target_edge_creation.push_back(s);
    problem.target_edge_set.set(la, lb, s);
  }
}

}  // namespace

SurfaceMorph make_surface_morph(const SurfacePair& pair, const PriorityControl& control,
                                Interpolation interpolation) {
  const TriangleMesh& sm = pair.source.mesh;
  const TriangleMesh& tm = pair.target.mesh;
  const int m = sm.num_vertices(), n = tm.num_vertices();
  const GlobalMatching g = global_matching(pair);

  SurfaceMorph morph;
  morph.source_mesh = pair.unrefined_source;
  morph.target_mesh = pair.unrefined_target;
  morph.source_vertex_count = m;
  morph.target_vertex_count = n;
  morph.matched_vertices =
      static_cast<int>(std::count_if(g.s2t.begin(), g.s2t.end(), [](int j) { return j >= 0; }));
  std::vector<MorphVertex>& vertices = morph.vertices;
  const std::vector<int> global_of_target =
      add_global_vertices(pair, g, partner_positions(pair, g), vertices);

  const OperationStamps stamps = stamp_operations(sm, tm, g.s2t, g.t2s, control);
  for (int v = 0; v < m; ++v) vertices[v].removal = stamps.removal[v];
  for (int j = 0; j < n; ++j)
    if (g.t2s[j] < 0) vertices[global_of_target[j]].insertion = stamps.insertion[j];
  if (pair.layout.edges.empty())
    keep_steiner_vertices_out_of_the_peak(vertices, pair.layout.source_steiner_vertices, m);
  else
    defer_removals_globally(vertices, std::min(m, n));
  morph.motion = std::make_shared<const MotionPlan>(plan_motion(interpolation, sm, tm, g.s2t));

  // One disk problem per patch (independent: in parallel, largest first).
  morph.patches.resize(pair.patches.size());
  parallel_for_largest_first(patch_sizes(pair), 0, [&](std::size_t p) {
    fill_patch_problem(pair.patches[p], vertices, global_of_target, stamps, morph.motion,
                       morph.patches[p]);
  });
  return morph;
}

}  // namespace metamorph
