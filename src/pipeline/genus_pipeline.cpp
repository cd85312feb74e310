#include "pipeline/genus_pipeline.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"
#include "layout/genus_layout.h"
#include "layout/system_of_loops.h"
#include "mesh/edge_rings.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {


/// One mesh cut open: its loops, their side parameters, the disk's boundary layout.
struct CutSurface {
  LoopSystem system;
  std::vector<std::vector<double>> params;  ///< per loop, per vertex of it
  BoundaryLayout layout;
};

/// Corners at the copies of the base; every side vertex gets its loop's parameter, walked the
/// way the side walks the loop, so the two copies of a loop vertex have s and exactly 1 - s.
BoundaryLayout disk_boundary(const LoopSystem& system,
                             const std::vector<std::vector<double>>& params,
                             const std::filesystem::path& file) {
  const TriangleMesh& disk = system.disk.mesh;
  const MeshTopology topology = analyze_topology(disk);
  BoundaryLayout layout = make_boundary_layout(disk, topology.boundary_loops[0], system.corners);
  std::vector<std::unordered_map<int, int>> index(system.loops.size());
  for (std::size_t j = 0; j < system.loops.size(); ++j)
    for (std::size_t i = 1; i + 1 < system.loops[j].size(); ++i)
      index[j][system.loops[j][i]] = static_cast<int>(i);
  for (int v : layout.loop) {
    if (layout.corner_index_of[v] >= 0) continue;
    const auto [j, direction] = system.word[layout.side_of[v]];
    const auto it = index[j].find(system.disk.original[v]);
    if (it == index[j].end()) throw InternalError("a disk side does not follow its loop");
    layout.param_of[v] = direction > 0 ? params[j][it->second] : 1.0 - params[j][it->second];
  }
  if (find_dividing_edge(disk, layout))
    throw InputError(file, "the cut disk has an interior edge joining two vertices of one side");
  return layout;
}

CutSurface cut_of(const TriangleMesh& mesh, const LoopSystem& system,
                  const std::filesystem::path& file) {
  CutSurface cut;
  cut.system = system;
  for (const auto& loop : cut.system.loops) cut.params.push_back(path_params(mesh, loop, file).take());
  cut.layout = disk_boundary(cut.system, cut.params, file);
  return cut;
}

/// The two copies of every loop vertex in the disk: [loop][vertex index in the loop] ->
/// {copy on the forward side, copy on the backward side}.
std::vector<std::vector<std::array<int, 2>>> loop_copies(const CutSurface& cut) {
  const LoopSystem& system = cut.system;
  std::vector<std::vector<std::array<int, 2>>> copies(system.loops.size());
  std::vector<std::unordered_map<int, int>> index(system.loops.size());
  for (std::size_t j = 0; j < system.loops.size(); ++j) {
    copies[j].assign(system.loops[j].size(), {-1, -1});
    for (std::size_t i = 1; i + 1 < system.loops[j].size(); ++i)
      index[j][system.loops[j][i]] = static_cast<int>(i);
  }
  for (int v : cut.layout.loop) {
    if (cut.layout.corner_index_of[v] >= 0) continue;
    const auto [j, direction] = system.word[cut.layout.side_of[v]];
    copies[j][index[j].at(system.disk.original[v])][direction > 0 ? 0 : 1] = v;
  }
  return copies;
}

/// VertexMatching() along the loops, once per loop for both of its sides: a source and a target
/// loop vertex are matched when they are mutual nearest neighbours by loop parameter and moving
/// both copies of the source vertex keeps the source embedding fold-over free (exact).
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
      if (k >= 0 && nearest(ss, ts[k]) == i) candidates.push_back({std::abs(ss[i] - ts[k]), 1.0 * i, 1.0 * k});
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& c : candidates) {
      const auto ls = source_copies[j][static_cast<int>(c[1])];
      const auto lt = target_copies[j][static_cast<int>(c[2])];
      const std::array<Point2, 2> old{pos[ls[0]], pos[ls[1]]};
      for (int side = 0; side < 2; ++side) pos[ls[side]] = patch.target_embedding.positions[lt[side]];
      if (folds_around(ls[0]) || folds_around(ls[1])) {
        pos[ls[0]] = old[0], pos[ls[1]] = old[1];
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        patch.matching.source_to_target[ls[side]] = lt[side];
        patch.matching.target_to_source[lt[side]] = ls[side];
        ++patch.matching.matched;
      }
    }
  }
}

/// The correspondence's features at least 3 rings away from the loops on both meshes: layout
/// corners inside the disks (a corner beside a loop leaves the paths no room).
std::vector<VertexPair> inside_corners(const SurfacePair& pair, const TriangleMesh& sm,
                                       const TriangleMesh& tm, const LoopSystem& s,
                                       const LoopSystem& t) {
  constexpr int kRings = 3;
  std::vector<VertexPair> out;
  if (!pair.correspondence) return out;
  const std::vector<int> ds = edge_rings_from(sm, s.loops, kRings),
                         dt = edge_rings_from(tm, t.loops, kRings);
  for (const VertexPair& p : feature_pairs(*pair.correspondence))
    if (p.source < sm.num_vertices() && p.target < tm.num_vertices() && ds[p.source] >= kRings &&
        dt[p.target] >= kRings)
      out.push_back(p);
  return out;
}

/// The base pair and the correspondence whose dense map guides the target's loops.
Correspondence genus_correspondence(const InputMesh& source, const InputMesh& target,
                                    const ClosedLayoutOptions& options, VertexPair& base) {
  CorrespondenceOptions c = options.correspondence;
  c.threads = options.threads;
  if (options.pairs && options.pairs->size() > 3)
    throw InputError(options.pairs_file,
                     "has " + std::to_string(options.pairs->size()) +
                         " pairs; meshes of genus g >= 1 take 1-3 (tried in turn as the base "
                         "vertex of the cut loops; all seed the correspondence)");
  if (options.pairs) {
    c.seeds.assign(options.pairs->begin(),
                   options.pairs->begin() + std::min<std::size_t>(3, options.pairs->size()));
    c.seeds_file = options.pairs_file;
  }
  Correspondence correspondence = find_correspondence(source.mesh, target.mesh, c);
  if (options.pairs && !options.pairs->empty())
    base = options.pairs->front();
  else if (!correspondence.features.empty())
    // Where the dense map sends it, so the loops' images start at the target's base.
    base = {correspondence.features.front().source,
            correspondence.dense[correspondence.features.front().source]};
  else
    base = {0, correspondence.dense[0]};
  return correspondence;
}

InputMesh refined(const InputMesh& input, TriangleMesh mesh) {
  InputMesh copy;
  copy.file = input.file;
  copy.topology = analyze_topology(mesh);
  copy.mesh = std::move(mesh);
  return copy;
}

/// The loops of `mesh` following `lead` (the other mesh's), guided by where `map` sends the
/// leader's loop vertices (the same word, so the same polygon).
/// \throw InputError naming `file` as find_system_of_loops does, or when the words differ
LoopSystem follow_loops(TriangleMesh& mesh, const LoopSystem& lead, const std::vector<int>& map,
                        int base, int rounds, const std::filesystem::path& file) {
  LoopSystemOptions follow{.follow = &lead, .refinement_rounds = rounds};
  for (const auto& loop : lead.loops) {
    std::vector<int>& image = follow.images.emplace_back(1, base);
    for (int v : loop)
      if (v < static_cast<int>(map.size())) image.push_back(map[v]);
    image.push_back(base);
  }
  LoopSystem system = find_system_of_loops(mesh, lead.loops.size() / 2, base, follow, file);
  if (system.word != lead.word)
    throw InputError(file, "its handles cannot be matched to the other mesh's (the loops cut "
                           "it into a different polygon)");
  return system;
}

/// A map from the target's vertices to the source's from the dense source -> target map: the
/// preimage where there is one, else (grown over the target's edges) a neighbour's.
std::vector<int> inverse_map(const std::vector<int>& dense, const TriangleMesh& sm,
                             const TriangleMesh& tm) {
  std::vector<int> inverse(tm.num_vertices(), -1), queue;
  for (int v = 0; v < std::min<int>(sm.num_vertices(), static_cast<int>(dense.size())); ++v)
    if (dense[v] >= 0 && dense[v] < tm.num_vertices() && inverse[dense[v]] < 0)
      inverse[dense[v]] = v, queue.push_back(dense[v]);
  std::vector<std::vector<int>> next(tm.num_vertices());
  for (const auto& [a, b] : unique_edges(tm)) next[a].push_back(b), next[b].push_back(a);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int w : next[queue[q]])
      if (inverse[w] < 0) inverse[w] = inverse[queue[q]], queue.push_back(w);
  for (int& v : inverse) v = std::max(v, 0);
  return inverse;
}

/// The two disks as one patch pair in a 4g-gon domain (every loop two of its sides).
/// \throw InputError as embed_disk does (a long-armed disk at genus 3 and more)
void one_disk(SurfacePair& out, const InputMesh& source, const InputMesh& target,
              TriangleMesh sm, TriangleMesh tm, const CutSurface& s, const CutSurface& t,
              VertexPair base, const ClosedLayoutOptions& options) {
  const int genus = source.topology.genus;
  out.source = refined(source, std::move(sm));
  out.target = refined(target, std::move(tm));
  out.unrefined_source = source.mesh;
  out.unrefined_target = target.mesh;
  PatchLayout& layout = out.layout;
  layout.features = {base};
  for (std::size_t j = 0; j < s.system.loops.size(); ++j) {
    layout.edges.push_back({0, 0});
    layout.source_paths.push_back(s.system.loops[j]);
    layout.target_paths.push_back(t.system.loops[j]);
  }
  layout.patches = {{0, 0, 0}};
  layout.source_face_patch.assign(out.source.mesh.num_faces(), 0);
  layout.target_face_patch.assign(out.target.mesh.num_faces(), 0);
  layout.source_steiner_vertices = s.system.steiner_vertices;
  layout.target_steiner_vertices = t.system.steiner_vertices;
  out.source_side_params = s.params;
  out.target_side_params = t.params;

  const auto embed_start = std::chrono::steady_clock::now();
  out.domain = DiskDomain(4 * genus);
  PatchPair& patch = out.patches.emplace_back();
  patch.source_mesh = s.system.disk.mesh;
  patch.target_mesh = t.system.disk.mesh;
  patch.source_vertex = s.system.disk.original;
  patch.target_vertex = t.system.disk.original;
  patch.source_layout = s.layout;
  patch.target_layout = t.layout;
  parallel_for(2, options.threads, [&](std::size_t side) {
    if (side == 0)
      patch.source_embedding =
          embed_disk(patch.source_mesh, patch.source_layout, out.domain, source.file).take();
    else
      patch.target_embedding =
          embed_disk(patch.target_mesh, patch.target_layout, out.domain, target.file).take();
  });
  patch.matching = match_vertices(
      {&patch.source_mesh, &patch.source_layout, patch.source_embedding.positions},
      {&patch.target_mesh, &patch.target_layout, patch.target_embedding.positions},
      {.match_sides = false, .forced = {}});
  match_loop_vertices(patch, s, t);
  out.embed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - embed_start).count();
}


/// The disks split into triangular patches (layout/genus_layout.h), embedded and matched as
/// the closed genus-0 pipeline does, glued crack-free along the shared sides.
/// \throw InputError as build_genus_layout and embed_patches do
void several_patches(SurfacePair& out, const InputMesh& source, const InputMesh& target,
                     TriangleMesh sm, TriangleMesh tm, const LoopSystem& s, const LoopSystem& t,
                     const ClosedLayoutOptions& options) {
  out.patches.clear();
  out.domain = DiskDomain(3);
  // Where no consistent layout joins the inside corners with the loops', they are given up,
  // then the sectors' corners too: at most three layouts, as each can take long (the layout
  // refines the meshes only once it succeeds).
  std::vector<VertexPair> inside = inside_corners(out, sm, tm, s, t);
  for (bool sectors = true;;) {
    Outcome<PatchLayout> layout = build_genus_layout(
        {&sm, &s, source.file}, {&tm, &t, target.file}, inside, sectors, options.pairs_file);
    if (layout.ok()) {
      out.layout = std::move(*layout);
      break;
    }
    if (inside.empty() && !sectors) layout.failure().raise();
    if (inside.empty()) sectors = false;
    out.features_dropped += static_cast<int>(inside.size());
    inside.clear();
  }
  out.layout.source_steiner_vertices = sm.num_vertices() - source.mesh.num_vertices();
  out.layout.target_steiner_vertices = tm.num_vertices() - target.mesh.num_vertices();
  out.source = refined(source, std::move(sm));
  out.target = refined(target, std::move(tm));
  out.unrefined_source = source.mesh;
  out.unrefined_target = target.mesh;
  const auto embed_start = std::chrono::steady_clock::now();
  if (Status failed = embed_patches(out, options.threads)) failed->raise();
  relax_patch_maps(out, options.relax_map, options.threads);
  match_patches(out, options.threads);
  out.embed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - embed_start).count();
}

/// Both meshes refined by and cut along corresponding systems of loops.
struct LoopPair {
  TriangleMesh sm, tm;
  LoopSystem s, t;
};

/// The loops from `base`: one mesh leads, the other follows where the dense map sends the
/// leader's loops; the source leads first. When the follower cannot follow (its loops so far
/// went around other handles, so no arc joins the sectors the leader's next one joins) the
/// roles swap, the source then following the inverse map. Both orders are tried with two rounds
/// of splits per arc for the follower first (enough for a thin sector; more seldom mend a
/// follower that went around another handle, and a 20k genus-2 pair spent a third of its time
/// on them), then with the full rounds; each leader's system is found once.
/// \throw InputError as find_system_of_loops and follow_loops do (the last failure)
LoopPair find_loops(const InputMesh& source, const InputMesh& target, VertexPair base,
                    const Correspondence& correspondence) {
  const int genus = source.topology.genus;
  const std::array<const InputMesh*, 2> lead_of{&source, &target}, follower_of{&target, &source};
  const std::array<int, 2> lead_base{base.source, base.target}, follow_base{base.target, base.source};
  std::array<std::optional<std::pair<TriangleMesh, LoopSystem>>, 2> leader;
  std::array<bool, 2> leader_failed{false, false};
  std::optional<std::vector<int>> inverse;
  std::optional<InputError> error;
  for (int rounds : {2, LoopSystemOptions{}.refinement_rounds})
    for (int role = 0; role < 2; ++role) {  // 0: the source leads
      if (leader_failed[role]) continue;
      try {
        if (!leader[role]) {
          TriangleMesh mesh = lead_of[role]->mesh;
          LoopSystem system = find_system_of_loops(mesh, genus, lead_base[role], {}, lead_of[role]->file);
          leader[role].emplace(std::move(mesh), std::move(system));
        }
      } catch (const InputError& e) {
        leader_failed[role] = true;
        error = e;
        continue;
      }
      if (role == 1 && !inverse) inverse = inverse_map(correspondence.dense, source.mesh, target.mesh);
      TriangleMesh mesh = follower_of[role]->mesh;
      try {
        LoopSystem followed = follow_loops(mesh, leader[role]->second,
                                           role == 0 ? correspondence.dense : *inverse,
                                           follow_base[role], rounds, follower_of[role]->file);
        if (role == 0) return {leader[0]->first, std::move(mesh), leader[0]->second, std::move(followed)};
        return {std::move(mesh), leader[1]->first, std::move(followed), leader[1]->second};
      } catch (const InputError& e) {
        error = e;
      }
    }
  throw *error;
}

/// Up to `count` base pairs: `first`, the correspondence's other features in order of
/// prominence, then source vertices farthest (in space) from the bases so far, each with the
/// dense map's image.
std::vector<VertexPair> automatic_bases(const TriangleMesh& source, const Correspondence& c,
                                        VertexPair first, std::size_t count) {
  std::vector<VertexPair> bases{first};
  for (std::size_t i = 1; i < c.features.size() && bases.size() < count; ++i)
    bases.push_back({c.features[i].source, c.dense[c.features[i].source]});
  std::vector<double> distance(source.num_vertices(), std::numeric_limits<double>::infinity());
  auto add = [&](int v) {
    for (int w = 0; w < source.num_vertices(); ++w)
      distance[w] = std::min(distance[w], (source.positions[w] - source.positions[v]).squaredNorm());
  };
  for (const VertexPair& b : bases) add(b.source);
  while (bases.size() < count) {
    const int v = static_cast<int>(std::max_element(distance.begin(), distance.end()) - distance.begin());
    if (distance[v] <= 0.0 || v >= static_cast<int>(c.dense.size())) break;
    bases.push_back({v, c.dense[v]});
    add(v);
  }
  return bases;
}

}  // namespace

SurfacePair prepare_genus_pair(const InputMesh& source, const InputMesh& target,
                              const ClosedLayoutOptions& options) {
  if ((signed_volume(source.mesh) > 0) != (signed_volume(target.mesh) > 0))
    throw InputError(target.file, "is oriented inside out relative to the source " +
                                      source.file.string() +
                                      " (the faces of one mesh face inwards)");
  const auto start = std::chrono::steady_clock::now();
  SurfacePair out;
  VertexPair base;
  out.correspondence = genus_correspondence(source, target, options, base);
  out.features_automatic = !options.pairs;
  out.feature_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Bases in turn (the --pairs seeds, then automatic_bases), until one gives loops and a disk
  // that embeds (the loops, and how evenly the disk spreads, depend much on the base; the seeds
  // steer the dense map that the follower's loops follow, whichever the base). Only then the first
  // bases whose disks folded are split into triangular patches (slower, and it seldom lays out
  // where one disk folds). Every step is bounded, so a pair that fails fails in bounded time.
  constexpr std::size_t kBases = 8, kPatchBases = 2;
  std::vector<VertexPair> bases;
  if (options.pairs) bases = *options.pairs;  // the seeds first, the first one the base
  for (const VertexPair& b : automatic_bases(source.mesh, *out.correspondence, base, kBases))
    if (bases.size() < kBases && std::none_of(bases.begin(), bases.end(), [&](const VertexPair& c) {
          return c.source == b.source;
        }))
      bases.push_back(b);
  std::vector<LoopPair> folded;
  std::optional<InputError> error;
  auto failed = [&](const InputError& e) {
    error = e;
    out.patches.clear();
    out.layout = PatchLayout{};
    ++out.embedding_retries;
  };
  for (const VertexPair& b : bases) {
    try {
      LoopPair loops = find_loops(source, target, b, *out.correspondence);
      if (!options.genus_patches) {
        try {
          one_disk(out, source, target, loops.sm, loops.tm, cut_of(loops.sm, loops.s, source.file),
                   cut_of(loops.tm, loops.t, target.file), b, options);
          return out;
        } catch (const InputError& e) {
          failed(e);
        }
      }
      if (folded.size() < kPatchBases) folded.push_back(std::move(loops));
    } catch (const InputError& e) {
      failed(e);
    }
    if (options.genus_patches && folded.size() == kPatchBases) break;
  }
  for (LoopPair& loops : folded) {
    try {
      several_patches(out, source, target, std::move(loops.sm), std::move(loops.tm), loops.s,
                      loops.t, options);
      return out;
    } catch (const InputError& e) {
      failed(e);
    }
  }
  throw *error;
}

}  // namespace metamorph
