#include "pipeline/genus_pipeline.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/stopwatch.h"
#include "layout/genus_layout.h"
#include "layout/hole_arcs.h"
#include "layout/system_of_loops.h"
#include "mesh/edge_rings.h"
#include "mesh/mesh_topology.h"
#include "pipeline/genus_disk.h"
#include "pipeline/loop_correspondence.h"
#include "pipeline/open_surface.h"

namespace metamorph {
namespace {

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

/// The loops of `mesh` following `lead` (the other mesh's), guided by where `map` sends the
/// leader's loop vertices (the same word, so the same polygon).
/// \return the Failure naming `file` as find_system_of_loops does, or when the words differ
Outcome<LoopSystem> follow_loops(TriangleMesh& mesh, const LoopSystem& lead,
                                 const std::vector<int>& map, int base, int rounds,
                                 const std::vector<char>& blocked,
                                 const std::filesystem::path& file) {
  LoopSystemOptions follow{.follow = &lead, .refinement_rounds = rounds, .blocked = blocked};
  for (const auto& loop : lead.loops) {
    std::vector<int>& image = follow.images.emplace_back(1, base);
    for (int v : loop)
      if (v < static_cast<int>(map.size())) image.push_back(map[v]);
    image.push_back(base);
  }
  Outcome<LoopSystem> system =
      find_system_of_loops(mesh, lead.loops.size() / 2, base, follow, file);
  if (system.ok() && system->word != lead.word)
    return Failure{file,
                   "its handles cannot be matched to the other mesh's (the loops cut it "
                   "into a different polygon)"};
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
  const std::vector<std::vector<int>> next = vertex_neighbours(tm);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int w : next[queue[q]])
      if (inverse[w] < 0) inverse[w] = inverse[queue[q]], queue.push_back(w);
  for (int& v : inverse) v = std::max(v, 0);
  return inverse;
}

/// The disks split into triangular patches (layout/genus_layout.h), embedded and matched as
/// the closed genus-0 pipeline does, glued crack-free along the shared sides.
/// \return the Failure of build_genus_layout or embed_patches
Status several_patches(SurfacePair& out, const InputMesh& source, const InputMesh& target,
                       TriangleMesh sm, TriangleMesh tm, const LoopSystem& s, const LoopSystem& t,
                       const ClosedLayoutOptions& options) {
  out.patches.clear();
  out.domain = DiskDomain(3);
  // Where no consistent layout joins the inside corners with the loops', they are given up,
  // then the sectors' corners too: at most three layouts, as each can take long (the layout
  // refines the meshes only once it succeeds).
  std::vector<VertexPair> inside = inside_corners(out, sm, tm, s, t);
  for (bool sectors = true;;) {
    Outcome<PatchLayout> layout = build_genus_layout({&sm, &s, source.file}, {&tm, &t, target.file},
                                                     inside, sectors, options.pairs_file);
    if (layout.ok()) {
      out.layout = std::move(*layout);
      break;
    }
    if (inside.empty() && !sectors) return layout.failure();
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
  if (Status failed = embed_patches(out, options.threads)) return failed;
  relax_patch_maps(out, options.relax_map, options.threads);
  match_patches(out, options.threads);
  out.embed_seconds = seconds_since(embed_start);
  return std::nullopt;
}

/// Both meshes refined by and cut along corresponding systems of loops.
struct LoopPair {
  TriangleMesh sm, tm;
  LoopSystem s, t;
  int leader = 0;  ///< 0: the source led, 1: the target
};

/// The loops from `base`: one mesh leads, the other follows where the dense map sends the
/// leader's loops; the source leads first. When the follower cannot follow (its loops so far
/// went around other handles, so no arc joins the sectors the leader's next one joins) the
/// roles swap, the source then following the inverse map. Both orders are tried with two rounds
/// of splits per arc for the follower first (enough for a thin sector; more seldom mend a
/// follower that went around another handle, and a 20k genus-2 pair spent a third of its time
/// on them), then with the full rounds; each leader's system is found once. `first_leader` 1:
/// only the target leads (where the source's lead strayed from the map). No loop passes a
/// `blocked` vertex (per mesh: an open mesh's caps).
/// \return the last Failure of find_system_of_loops or follow_loops
Outcome<LoopPair> find_loops(const InputMesh& source, const InputMesh& target, VertexPair base,
                             const Correspondence& correspondence,
                             const std::array<std::vector<char>, 2>& blocked, int first_leader) {
  const int genus = source.topology.genus;
  const std::array<const InputMesh*, 2> lead_of{&source, &target}, follower_of{&target, &source};
  const std::array<int, 2> lead_base{base.source, base.target},
      follow_base{base.target, base.source};
  std::array<std::optional<std::pair<TriangleMesh, LoopSystem>>, 2> leader;
  std::array<bool, 2> leader_failed{false, false};
  std::optional<std::vector<int>> inverse;
  Failure last;
  for (int rounds : {2, LoopSystemOptions{}.refinement_rounds})
    for (int r = 0; r < (first_leader == 0 ? 2 : 1); ++r) {
      const int role = (first_leader + r) % 2;  // 0: the source leads
      if (leader_failed[role]) continue;
      if (!leader[role]) {
        TriangleMesh mesh = lead_of[role]->mesh;
        Outcome<LoopSystem> system = find_system_of_loops(
            mesh, genus, lead_base[role], {.blocked = blocked[role]}, lead_of[role]->file);
        if (!system.ok()) {
          leader_failed[role] = true;
          last = system.failure();
          continue;
        }
        leader[role].emplace(std::move(mesh), std::move(*system));
      }
      if (role == 1 && !inverse)
        inverse = inverse_map(correspondence.dense, source.mesh, target.mesh);
      TriangleMesh mesh = follower_of[role]->mesh;
      Outcome<LoopSystem> followed =
          follow_loops(mesh, leader[role]->second, role == 0 ? correspondence.dense : *inverse,
                       follow_base[role], rounds, blocked[1 - role], follower_of[role]->file);
      if (!followed.ok()) {
        last = followed.failure();
        continue;
      }
      if (role == 0)
        return LoopPair{leader[0]->first, std::move(mesh), leader[0]->second, std::move(*followed),
                        0};
      return LoopPair{std::move(mesh), leader[1]->first, std::move(*followed), leader[1]->second,
                      1};
    }
  return last;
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
      distance[w] =
          std::min(distance[w], (source.positions[w] - source.positions[v]).squaredNorm());
  };
  for (const VertexPair& b : bases) add(b.source);
  while (bases.size() < count) {
    const int v =
        static_cast<int>(std::max_element(distance.begin(), distance.end()) - distance.begin());
    if (distance[v] <= 0.0 || v >= static_cast<int>(c.dense.size())) break;
    bases.push_back({v, c.dense[v]});
    add(v);
  }
  return bases;
}

/// An open mesh's caps (pipeline/open_surface.h: a cone per boundary loop) for the loops: the
/// capped mesh and the vertices no loop may pass (cones and rims). A closed mesh as it is.
struct Capped {
  InputMesh mesh;
  std::array<std::vector<char>, 2> blocked;  ///< with the rims' neighbours, without
};
Capped capped(const InputMesh& in) {
  const auto& rims = in.topology.boundary_loops;
  if (rims.empty()) return {in, {}};
  const int cones = static_cast<int>(rims.size());
  return {make_input_mesh(capped_mesh(in.mesh, rims), in.file),
          {cap_vertices(in.mesh, cones, rims, true), cap_vertices(in.mesh, cones, rims, false)}};
}

/// Bases at least two rings from every boundary loop on both meshes (no loop may pass a rim or
/// its neighbours, layout/hole_arcs.h cap_vertices).
void keep_off_rims(std::vector<VertexPair>& bases, const InputMesh& source,
                   const InputMesh& target) {
  if (source.topology.boundary_loops.empty()) return;
  constexpr int kRings = 2;
  const std::vector<int> ds = edge_rings_from(source.mesh, source.topology.boundary_loops, kRings),
                         dt = edge_rings_from(target.mesh, target.topology.boundary_loops, kRings);
  std::erase_if(bases, [&](const VertexPair& b) {
    return b.source >= source.mesh.num_vertices() || b.target >= target.mesh.num_vertices() ||
           ds[b.source] < kRings || dt[b.target] < kRings;
  });
}

/// Open meshes: the loops found on the capped meshes, the caps dropped again, and per hole an
/// arc from the base to it, the target's following the source's (layout/hole_arcs.h); then the
/// one disk pair.
Status open_disk(SurfacePair& out, const InputMesh& source, const InputMesh& target, LoopPair loops,
                 VertexPair base, const ClosedLayoutOptions& options) {
  const auto &srims = source.topology.boundary_loops, &trims = target.topology.boundary_loops;
  const int holes = static_cast<int>(srims.size());
  TriangleMesh sm = uncap(loops.sm, source.mesh.num_vertices(), holes, loops.s);
  TriangleMesh tm = uncap(loops.tm, target.mesh.num_vertices(), holes, loops.t);
  // --pairs on boundary vertices tie their loops (the others by the loops' fit) and are where
  // the arcs end, so the two rims' parameters start at corresponding vertices.
  std::vector<int> tied(holes, -1);
  std::vector<std::vector<int>> on_loop(holes);
  if (options.pairs)
    tied = loops_tied_by_pairs(source, target, *options.pairs, options.pairs_file, on_loop);
  HoleArcOptions lead;
  for (int l = 0; l < holes; ++l)
    lead.ends.push_back(on_loop[l].empty() ? -1 : (*options.pairs)[on_loop[l][0]].source);
  Outcome<DiskCut> sd = cut_holes(sm, loops.s, srims, lead, source.file);
  if (!sd.ok()) return sd.failure();
  HoleArcOptions follow{.follow = &*sd, .images = {}, .hole_of = {}, .ends = {}};
  const LoopCorrespondence fit = match_boundary_loops(capped_mesh(source.mesh, srims), srims,
                                                      capped_mesh(target.mesh, trims), trims, tied);
  follow.hole_of = fit.target_loop_of;
  const std::vector<int>& dense = out.correspondence->dense;
  const int loop_paths = static_cast<int>(sd->paths.size()) - 2 * holes;
  for (int l = 0; l < holes; ++l) {
    std::vector<int>& image = follow.images.emplace_back();
    for (int v : sd->paths[loop_paths + l])
      if (v < static_cast<int>(dense.size()) && dense[v] >= 0) image.push_back(dense[v]);
  }
  for (int l = 0; l < holes; ++l) {
    // The target's arc ends at the rim vertex nearest where the source's arc end maps.
    const int h = sd->paths[loop_paths + l].back();
    const Vec3 image = target.mesh.positions[h < static_cast<int>(dense.size()) ? dense[h] : 0];
    const std::vector<int>& rim = trims[follow.hole_of[l]];
    const bool paired = !on_loop[l].empty() && (*options.pairs)[on_loop[l][0]].source == h;
    follow.ends.push_back(paired ? (*options.pairs)[on_loop[l][0]].target
                                 : *std::min_element(rim.begin(), rim.end(), [&](int x, int y) {
                                     return (tm.positions[x] - image).squaredNorm() <
                                            (tm.positions[y] - image).squaredNorm();
                                   }));
  }
  Outcome<DiskCut> td = cut_holes(tm, loops.t, trims, follow, target.file);
  if (!td.ok()) return td.failure();
  Outcome<CutSurface> s = cut_of(sm, std::move(*sd), source.file);
  if (!s.ok()) return s.failure();
  Outcome<CutSurface> t = cut_of(tm, std::move(*td), target.file);
  if (!t.ok()) return t.failure();
  return one_disk(out, source, target, std::move(sm), std::move(tm), *s, *t, base, options);
}

/// How far the one disk's gluing strays from the correspondence: the largest distance, over the
/// source's loop and arc vertices, between where the disk sends one (the target path's point at
/// its side parameter) and where the dense map sends it, relative to the target's bounding-box
/// diagonal. A follower whose loop went round another handle than its image (it could not
/// follow: a sector or an earlier loop in the way) strays by a handle's distance.
double handle_stray(const SurfacePair& pair, const std::vector<int>& dense) {
  const TriangleMesh& tm = pair.target.mesh;
  Vec3 lo = tm.positions[0], hi = lo;
  for (const Vec3& p : tm.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const int loops = static_cast<int>(pair.layout.edges.size());
  double worst = 0.0;
  for (int j = 0; j < loops; ++j) {
    if (pair.layout.edges[j][0] != 0) continue;  // a rim (the loops and arcs leave the base)
    const auto &sp = pair.layout.source_paths[j], &tp = pair.layout.target_paths[j];
    const auto &ss = pair.source_side_params[j], &ts = pair.target_side_params[j];
    for (std::size_t i = 1; i + 1 < sp.size(); ++i) {
      if (sp[i] >= static_cast<int>(dense.size()) || dense[sp[i]] < 0) continue;
      const std::size_t k = std::clamp<std::size_t>(
          std::upper_bound(ts.begin(), ts.end(), ss[i]) - ts.begin(), 1, ts.size() - 1);
      const double f = std::clamp((ss[i] - ts[k - 1]) / (ts[k] - ts[k - 1]), 0.0, 1.0);
      const Vec3 at = (1.0 - f) * tm.positions[tp[k - 1]] + f * tm.positions[tp[k]];
      worst = std::max(worst, (at - tm.positions[dense[sp[i]]]).norm());
    }
  }
  return worst / std::max((hi - lo).norm(), 1e-300);
}

/// The closed meshes' one disk pair, from their loops alone.
Status closed_disk(SurfacePair& out, const InputMesh& source, const InputMesh& target,
                   const LoopPair& loops, VertexPair base, const ClosedLayoutOptions& options) {
  Outcome<CutSurface> s = cut_of(loops.sm, loop_disk(loops.s), source.file);
  if (!s.ok()) return s.failure();
  Outcome<CutSurface> t = cut_of(loops.tm, loop_disk(loops.t), target.file);
  if (!t.ok()) return t.failure();
  return one_disk(out, source, target, loops.sm, loops.tm, *s, *t, base, options);
}

/// The bases to cut from, in the order they are tried: the --pairs seeds (the first one the
/// base), then automatic_bases() of the correspondence, kept off the rims, at most kBases.
std::vector<VertexPair> cutting_bases(const InputMesh& source, const InputMesh& target,
                                      const ClosedLayoutOptions& options,
                                      const Correspondence& correspondence, VertexPair base) {
  constexpr std::size_t kBases = 8;
  std::vector<VertexPair> bases;
  if (options.pairs) bases = *options.pairs;
  for (const VertexPair& b : automatic_bases(source.mesh, correspondence, base, 2 * kBases))
    if (std::none_of(bases.begin(), bases.end(),
                     [&](const VertexPair& c) { return c.source == b.source; }))
      bases.push_back(b);
  keep_off_rims(bases, source, target);
  if (bases.size() > kBases) bases.resize(kBases);
  return bases;
}

/// The search for a cut disk over the cutting bases, in turn (the --pairs seeds, then
/// automatic_bases), until one gives loops and a disk that embeds (the loops, and how evenly the
/// disk spreads, depend much on the base; the seeds steer the dense map that the follower's loops
/// follow, whichever the base). Only then the first bases whose disks folded are split into
/// triangular patches (slower, and it seldom lays out where one disk folds; closed meshes only).
/// Every step is bounded, so a pair that fails fails in bounded time, with the last failure.
struct DiskSearch {
  static constexpr std::size_t kPatchBases = 2;
  // A disk whose gluing strays from the correspondence by a handle's distance (a follower that
  // went round another handle) is kept only as the best so far: the other leader, then other
  // bases, are tried, at most kStrayTries such disks in all (generated pairs of different shapes
  // stray by 0.05-0.08 of the diagonal, a loop round a neighbouring handle by 0.25-0.8; four
  // tries left a far-apart genus-3 pair on another handle).
  static constexpr double kStray = 0.1;
  static constexpr int kStrayTries = 8;

  const InputMesh& source;
  const InputMesh& target;
  const Capped& cs;
  const Capped& ct;
  const ClosedLayoutOptions& options;
  SurfacePair out;  ///< the pair being built (its correspondence set)
  bool open = !source.topology.boundary_loops.empty();
  std::vector<LoopPair> folded;
  Failure last{source.file, "has no vertex two rings away from its boundary loops to cut from"};
  std::optional<SurfacePair> best;
  double best_stray = std::numeric_limits<double>::infinity();
  int strays = 0;
  bool done_with_out = false;  ///< try_base's result is `out` itself, not `best`

  void failed(const Failure& f) {
    last = f;
    out.patches.clear();
    out.layout = PatchLayout{};
    ++out.embedding_retries;
  }

  /// Tries base b with either mesh leading; true when a disk that does not stray is found.
  bool try_base(const VertexPair& b) {
    for (int first_leader = 0; first_leader < 2 && strays < kStrayTries; ++first_leader) {
      Outcome<LoopPair> loops = find_loops(cs.mesh, ct.mesh, b, *out.correspondence,
                                           {cs.blocked[0], ct.blocked[0]}, first_leader);
      // Holes beside a handle: loops beside the rims then (the arcs split their way past).
      if (!loops.ok() && open)
        loops = find_loops(cs.mesh, ct.mesh, b, *out.correspondence, {cs.blocked[1], ct.blocked[1]},
                           first_leader);
      if (!loops.ok()) {
        failed(loops.failure());
        break;
      }
      if (options.genus_patches && !open) {
        if (folded.size() < kPatchBases) folded.push_back(std::move(*loops));
        break;
      }
      const Status status = open ? open_disk(out, source, target, *loops, b, options)
                                 : closed_disk(out, source, target, *loops, b, options);
      if (status) {
        failed(*status);
        if (!open && first_leader == 0 && folded.size() < kPatchBases)
          folded.push_back(std::move(*loops));
        break;
      }
      const double stray = handle_stray(out, out.correspondence->dense);
      if (stray <= kStray && !best) {
        done_with_out = true;
        return true;
      }
      if (stray < best_stray) best_stray = stray, best = out;
      if (stray <= kStray) break;
      ++strays;
      failed(Failure{target.file, "its loops stray from the correspondence"});
      if (loops->leader == 1) break;  // the target led already
    }
    return best && best_stray <= kStray;
  }

  SurfacePair take_result() { return done_with_out ? std::move(out) : std::move(*best); }

  bool exhausted() const {
    return strays >= kStrayTries || (options.genus_patches && folded.size() == kPatchBases);
  }

  /// The folded bases' disks split into triangular patches, else the last failure.
  SurfacePair several_patches_or_raise() {
    for (LoopPair& loops : folded) {
      const Status status = several_patches(out, source, target, std::move(loops.sm),
                                            std::move(loops.tm), loops.s, loops.t, options);
      if (!status) return std::move(out);
      failed(*status);
    }
    last.raise();
  }
};

}  // namespace

SurfacePair prepare_genus_pair(const InputMesh& source, const InputMesh& target,
                               const ClosedLayoutOptions& options) {
  const Capped cs = capped(source), ct = capped(target);
  const bool open = !source.topology.boundary_loops.empty();
  if ((signed_volume(cs.mesh.mesh) > 0) != (signed_volume(ct.mesh.mesh) > 0))
    throw InputError(target.file, "is oriented inside out relative to the source " +
                                      source.file.string() +
                                      " (the faces of one mesh face inwards)");
  const auto start = std::chrono::steady_clock::now();
  SurfacePair out;
  VertexPair base;
  // The pairs' loop ties are checked before the pairs seed the correspondence: pairs that tie
  // one loop to two are refused for that, not for what they would ask of the map (a reflection).
  if (open && options.pairs) {
    std::vector<std::vector<int>> on_loop;
    (void)loops_tied_by_pairs(source, target, *options.pairs, options.pairs_file, on_loop);
  }
  out.correspondence = genus_correspondence(source, target, options, base);
  out.features_automatic = !options.pairs;
  out.feature_seconds = seconds_since(start);
  DiskSearch search{source, target, cs, ct, options, std::move(out)};
  for (const VertexPair& b :
       cutting_bases(source, target, options, *search.out.correspondence, base)) {
    if (search.try_base(b)) return search.take_result();
    if (search.exhausted()) break;
  }
  if (search.best) return std::move(*search.best);
  return search.several_patches_or_raise();
}

}  // namespace metamorph
