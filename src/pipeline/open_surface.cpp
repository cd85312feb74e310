#include "pipeline/open_surface.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "mesh/edge_rings.h"
#include "pipeline/closed_preparation.h"
#include "pipeline/loop_correspondence.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

using Loops = std::vector<std::vector<int>>;

/// Loop index of every vertex (-1 off the boundary).
std::vector<int> loop_index(int vertices, const Loops& loops) {
  std::vector<int> of(vertices, -1);
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (int v : loops[l]) of[v] = static_cast<int>(l);
  return of;
}

/// The pairs that lie on loops, tying them: per source loop the target loop (-1: untied) and
/// the pairs on it. \throw InputError as cap_open_pair documents.
std::vector<int> tie_loops(const std::vector<int>& sl, const std::vector<int>& tl, int loops,
                           const std::vector<VertexPair>& pairs, const fs::path& file,
                           std::vector<std::vector<int>>& on_loop) {
  std::vector<int> to(loops, -1), from(loops, -1), by_source(loops, -1), by_target(loops, -1);
  on_loop.assign(loops, {});
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
    const int a = sl[pairs[i].source], c = tl[pairs[i].target];
    if (a < 0 && c < 0) continue;
    if (a < 0 || c < 0)
      throw InputError(file, describe_pair(i, pairs[i]) +
                                 " ties a boundary vertex to a vertex off the boundary");
    const bool two_targets = to[a] >= 0 && to[a] != c, two_sources = from[c] >= 0 && from[c] != a;
    if (two_targets || two_sources) {
      const int other = two_targets ? by_source[a] : by_target[c];
      throw InputError(file,
                       describe_pair(other, pairs[other]) + " and " + describe_pair(i, pairs[i]) +
                           (two_targets ? " tie one source boundary loop to two target loops"
                                        : " tie two source boundary loops to one target loop"));
    }
    to[a] = c, from[c] = a, by_source[a] = i, by_target[c] = i;
    on_loop[a].push_back(i);
  }
  return to;
}

/// Cumulative arc length along a loop from its first vertex (n + 1 entries).
std::vector<double> arc_lengths(const TriangleMesh& mesh, const std::vector<int>& loop) {
  std::vector<double> arc{0.0};
  for (std::size_t i = 0; i < loop.size(); ++i)
    arc.push_back(arc.back() +
                  (mesh.positions[loop[(i + 1) % loop.size()]] - mesh.positions[loop[i]]).norm());
  return arc;
}

/// The loop position strictly between positions `from` and `to` (cyclic; from == to: the whole
/// loop) near `fraction` of the arc's length from `from`, or -1 when the arc has no inner
/// vertex. Within a tenth of the arc around that point the vertex with the most neighbours
/// wins: a corner with room on the surface side lets the layout's paths leave it without
/// Steiner vertices.
int vertex_near(const std::vector<double>& arc, const std::vector<int>& loop,
                const std::vector<int>& valence, int from, int to, double fraction) {
  const int n = static_cast<int>(arc.size()) - 1;
  const double total = arc.back();
  auto along = [&](int p) {  // arc length from `from` to p
    const double d = arc[p] - arc[from];
    return d < 0 ? d + total : d;
  };
  const int steps = to == from ? n : (to - from + n) % n;
  const double length = to == from ? total : along(to), goal = fraction * length;
  int best = -1;
  for (int k = 1; k < steps; ++k) {
    const int p = (from + k) % n;
    if (best < 0 || std::abs(along(p) - goal) < std::abs(along(best) - goal)) best = p;
  }
  if (best < 0) return -1;
  const int nearest = best;
  for (int k = 1; k < steps; ++k) {
    const int p = (from + k) % n;
    if (std::abs(along(p) - goal) <= 0.1 * length &&
        (valence[loop[p]] > valence[loop[best]] ||
         (valence[loop[p]] == valence[loop[best]] &&
          std::abs(along(p) - goal) < std::abs(along(best) - goal))))
      best = p;
  }
  return valence[loop[best]] > valence[loop[nearest]] ? best : nearest;
}

/// Distinct neighbours of every vertex.
std::vector<int> valences(const TriangleMesh& mesh) {
  std::vector<std::vector<int>> next(mesh.num_vertices());
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      next[f[i]].push_back(f[(i + 1) % 3]);
      next[f[(i + 1) % 3]].push_back(f[i]);
    }
  std::vector<int> out(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    std::sort(next[v].begin(), next[v].end());
    out[v] = static_cast<int>(std::unique(next[v].begin(), next[v].end()) - next[v].begin());
  }
  return out;
}

struct OpenLoopPair {
  const std::vector<int>* source_loop;
  const std::vector<int>* target_loop;
};

/// The vertex of each loop farthest along one direction across it (the source's x axis, or y
/// where x is along the loop's normal), turned onto the target by the fit; as loop positions.
std::array<int, 2> facing_corner(const OpenLoopPair& loops, const InputMesh& source,
                                 const InputMesh& target, const LoopCorrespondence& fit) {
  const std::vector<int>&sloop = *loops.source_loop, &tloop = *loops.target_loop;
  const Vec3 source_normal = loop_normal(source.mesh, sloop),
             target_normal = loop_normal(target.mesh, tloop);
  Vec3 across = Vec3::UnitX() - source_normal.x() * source_normal;
  if (across.norm() < 0.3) across = Vec3::UnitY() - source_normal.y() * source_normal;
  Vec3 turned = fit.rotation * across;
  turned -= turned.dot(target_normal) * target_normal;
  auto farthest = [](const TriangleMesh& mesh, const std::vector<int>& loop, const Vec3& d) {
    int best = 0;
    for (int i = 1; i < static_cast<int>(loop.size()); ++i)
      if (mesh.positions[loop[i]].dot(d) > mesh.positions[loop[best]].dot(d)) best = i;
    return best;
  };
  return {farthest(source.mesh, sloop, across), farthest(target.mesh, tloop, turned)};
}

/// The corners of a loop pair as loop positions: the given pairs (in the same cyclic order on
/// both loops), or one facing a common direction under the loops' fit and two more near the
/// thirds of both loops; given pairs are topped up with the middles of the longest arcs until
/// there are three. Three, not four: every corner of a loop is a layout feature with little
/// room on the surface side (two of its neighbours are on the loop), and on generated holed
/// pairs four corners per loop needed about twice the Steiner vertices.
std::vector<std::array<int, 2>> loop_corners(const OpenLoopPair& loops, const InputMesh& source,
                                             const InputMesh& target, const LoopCorrespondence& fit,
                                             const std::vector<VertexPair>& pairs,
                                             const std::vector<int>& given,
                                             const fs::path& pairs_file) {
  const std::vector<int>&sloop = *loops.source_loop, &tloop = *loops.target_loop;
  const int sn = static_cast<int>(sloop.size()), tn = static_cast<int>(tloop.size());
  auto position = [](const std::vector<int>& loop, int v) {
    return static_cast<int>(std::find(loop.begin(), loop.end(), v) - loop.begin());
  };
  std::vector<std::array<int, 2>> corners;
  for (int i : given)
    corners.push_back({position(sloop, pairs[i].source), position(tloop, pairs[i].target)});
  if (corners.empty()) corners.push_back(facing_corner(loops, source, target, fit));
  std::sort(corners.begin(), corners.end());
  int turns = 0;
  for (std::size_t i = 0; i < corners.size(); ++i)
    turns += (corners[(i + 1) % corners.size()][1] - corners[i][1] + tn) % tn;
  if (corners.size() > 1 && turns != tn) {
    std::string named;
    for (int i : given) named += (named.empty() ? "" : ", ") + describe_pair(i, pairs[i]);
    throw InputError(pairs_file, named +
                                     " lie on one boundary loop of each mesh but not in the same "
                                     "cyclic order along the two loops");
  }
  const std::vector<double> sarc = arc_lengths(source.mesh, sloop);
  const std::vector<double> tarc = arc_lengths(target.mesh, tloop);
  const std::vector<int> sv = valences(source.mesh), tv = valences(target.mesh);
  if (given.empty()) {
    // Thirds of both loops from the first corner.
    const std::array<int, 2> first = corners[0];
    for (double fraction : {1.0 / 3.0, 0.5}) {
      const std::array<int, 2> from = corners.back();
      const int ms = vertex_near(sarc, sloop, sv, from[0], first[0], fraction);
      const int mt = vertex_near(tarc, tloop, tv, from[1], first[1], fraction);
      if (ms < 0 || mt < 0) break;
      corners.push_back({ms, mt});
    }
  }
  // Given pairs: the middles of the longest arcs until there are three.
  while (corners.size() < 3) {
    int best = -1;
    double longest = -1.0;
    std::array<int, 2> middle{};
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const auto &a = corners[i], &b = corners[(i + 1) % corners.size()];
      const int ms = vertex_near(sarc, sloop, sv, a[0], b[0], 0.5);
      const int mt = vertex_near(tarc, tloop, tv, a[1], b[1], 0.5);
      const double length = a[0] == b[0]
                                ? sarc.back()
                                : std::fmod(sarc[b[0]] - sarc[a[0]] + sarc.back(), sarc.back());
      if (ms >= 0 && mt >= 0 && length > longest)
        longest = length, best = static_cast<int>(i), middle = {ms, mt};
    }
    if (best < 0) break;
    corners.insert(corners.begin() + best + 1, middle);
  }
  if (corners.size() < 3)
    throw InputError(sn < 3 ? source.file : target.file,
                     "has a boundary loop with fewer than 3 vertices");
  std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
  return corners;
}

/// The loop's vertices from position `from` to position `to` (both included), in loop order.
std::vector<int> loop_arc(const std::vector<int>& loop, int from, int to) {
  const int n = static_cast<int>(loop.size());
  std::vector<int> arc{loop[from]};
  for (int p = from; p != to;) arc.push_back(loop[p = (p + 1) % n]);
  return arc;
}

/// The pairs whose two vertices are at least `rings` edges away from every loop: a layout
/// corner right beside a loop would leave the paths no room.
std::vector<VertexPair> away_from_loops(const std::vector<VertexPair>& pairs,
                                        const InputMesh& source, const InputMesh& target,
                                        int rings = 3) {
  const std::vector<int> ds = edge_rings_from(source.mesh, source.topology.boundary_loops, rings);
  const std::vector<int> dt = edge_rings_from(target.mesh, target.topology.boundary_loops, rings);
  std::vector<VertexPair> out;
  for (const VertexPair& p : pairs)
    if (ds[p.source] >= rings && dt[p.target] >= rings) out.push_back(p);
  return out;
}

}  // namespace

/// The mesh with every loop closed by a fan around a cone at the loop's centroid. A loop runs
/// along its faces' directed edges (mesh_topology.cpp), so the cap face of loop edge a -> b is
/// (b, a, cone): the capped mesh is oriented as the input.
TriangleMesh capped_mesh(const TriangleMesh& in, const std::vector<std::vector<int>>& loops) {
  TriangleMesh mesh = in;
  for (const std::vector<int>& loop : loops) {
    Vec3 centroid = Vec3::Zero();
    for (int v : loop) centroid += in.positions[v];
    const int cone = mesh.num_vertices();
    mesh.positions.push_back(centroid / static_cast<double>(loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i)
      mesh.faces.push_back({loop[(i + 1) % loop.size()], loop[i], cone});
  }
  return mesh;
}

std::vector<int> loops_tied_by_pairs(const InputMesh& source, const InputMesh& target,
                                     const std::vector<VertexPair>& pairs,
                                     const fs::path& pairs_file,
                                     std::vector<std::vector<int>>& on_loop) {
  const Loops& sloops = source.topology.boundary_loops;
  return tie_loops(loop_index(source.mesh.num_vertices(), sloops),
                   loop_index(target.mesh.num_vertices(), target.topology.boundary_loops),
                   static_cast<int>(sloops.size()), pairs, pairs_file, on_loop);
}

CappedPair cap_open_pair(const InputMesh& source, const InputMesh& target,
                         const std::optional<std::vector<VertexPair>>& pairs,
                         const fs::path& pairs_file) {
  const Loops& sloops = source.topology.boundary_loops;
  const Loops& tloops = target.topology.boundary_loops;
  CappedPair out;
  out.loops = static_cast<int>(sloops.size());
  const int m = source.mesh.num_vertices(), n = target.mesh.num_vertices();
  const std::vector<int> sl = loop_index(m, sloops), tl = loop_index(n, tloops);
  std::vector<std::vector<int>> on_loop(out.loops);  // indices into *pairs
  out.target_loop_of.assign(out.loops, -1);
  if (pairs) out.target_loop_of = tie_loops(sl, tl, out.loops, *pairs, pairs_file, on_loop);
  out.loops_automatic =
      std::count(out.target_loop_of.begin(), out.target_loop_of.end(), -1) == out.loops;
  out.source = make_input_mesh(capped_mesh(source.mesh, sloops), source.file);
  out.target = make_input_mesh(capped_mesh(target.mesh, tloops), target.file);
  const LoopCorrespondence fit =
      match_boundary_loops(out.source.mesh, sloops, out.target.mesh, tloops, out.target_loop_of);
  out.target_loop_of = fit.target_loop_of;
  for (int l = 0; l < out.loops; ++l) {
    const std::vector<int>& sloop = sloops[l];
    const std::vector<int>& tloop = tloops[out.target_loop_of[l]];
    const std::vector<std::array<int, 2>> corners =
        loop_corners({&sloop, &tloop}, source, target, fit,
                     pairs ? *pairs : std::vector<VertexPair>{}, on_loop[l], pairs_file);
    const int cone = static_cast<int>(out.features.size());
    out.cone_features.push_back(cone);
    out.features.push_back({m + l, n + out.target_loop_of[l]});
    const int k = static_cast<int>(corners.size());
    for (const auto& c : corners) out.features.push_back({sloop[c[0]], tloop[c[1]]});
    for (int c = 0; c < k; ++c) {
      const auto &from = corners[c], &to = corners[(c + 1) % k];
      out.seed_paths.push_back({cone,
                                cone + 1 + c,
                                {m + l, sloop[from[0]]},
                                {n + out.target_loop_of[l], tloop[from[1]]}});
      out.seed_paths.push_back({cone + 1 + c, cone + 1 + (c + 1) % k,
                                loop_arc(sloop, from[0], to[0]), loop_arc(tloop, from[1], to[1])});
    }
  }
  if (pairs)
    for (const VertexPair& p : *pairs)
      if (sl[p.source] < 0) out.features.push_back(p);  // inside: an ordinary layout corner
  return out;
}

void drop_cap_patches(SurfaceMorph& morph, const SurfacePair& pair, const CappedPair& caps,
                      const InputMesh& source, const InputMesh& target) {
  for (int side = 0; side < 2; ++side) {
    const InputMesh& in = side == 0 ? source : target;
    const auto& paths = side == 0 ? pair.layout.source_paths : pair.layout.target_paths;
    std::unordered_set<std::uint64_t> path_edges;
    for (const std::vector<int>& path : paths)
      for (std::size_t i = 0; i + 1 < path.size(); ++i)
        path_edges.insert(undirected_edge_key(path[i], path[i + 1]));
    for (const std::vector<int>& loop : in.topology.boundary_loops)
      for (std::size_t i = 0; i < loop.size(); ++i)
        if (!path_edges.contains(undirected_edge_key(loop[i], loop[(i + 1) % loop.size()])))
          throw InternalError("a boundary loop edge is not a patch side");
  }
  std::vector<PatchMorph> kept;
  for (std::size_t p = 0; p < morph.patches.size(); ++p) {
    const std::array<int, 3>& corners = pair.layout.patches[p];
    const bool cap = std::any_of(corners.begin(), corners.end(), [&](int f) {
      return std::count(caps.cone_features.begin(), caps.cone_features.end(), f) > 0;
    });
    if (!cap) kept.push_back(std::move(morph.patches[p]));
  }
  morph.patches = std::move(kept);
  morph.source_mesh = source.mesh;
  morph.target_mesh = target.mesh;
  // The bound m + n - k on the vertices of a frame holds for the refined, capped meshes; in
  // the inputs' counts it reads m + n - (k - cones - Steiner vertices), and the cones are in no
  // frame. So `matched_vertices` counts the matches less the cones and Steiner vertices.
  morph.matched_vertices -=
      caps.loops + pair.layout.source_steiner_vertices + pair.layout.target_steiner_vertices;
}

OpenPair prepare_open_pair(const InputMesh& source, const InputMesh& target,
                           const std::optional<std::vector<VertexPair>>& pairs,
                           ClosedLayoutOptions options) {
  CappedPair caps = cap_open_pair(source, target, pairs, options.pairs_file);
  // Without pairs, the correspondence stage's features away from the loops (nose, ear and chin
  // tips) become corners too, as on closed meshes; an unsure map gives none.
  std::optional<Correspondence> correspondence;
  std::vector<VertexPair> inside;
  if (!pairs && options.intrinsic && source.mesh.num_vertices() >= 100 &&
      target.mesh.num_vertices() >= 100) {
    CorrespondenceOptions c = options.correspondence;
    c.threads = options.threads;
    correspondence = find_correspondence(source.mesh, target.mesh, c);
    if (!correspondence->unsure)
      inside = away_from_loops(feature_pairs(*correspondence), source, target);
  }
  options.pairs = caps.features;
  options.pairs->insert(options.pairs->end(), inside.begin(), inside.end());
  options.seed_paths = caps.seed_paths;
  options.dense_features = false;
  OpenPair out{std::move(caps), {}};
  Outcome<SurfacePair> closed = try_closed_pair(out.caps.source, out.caps.target, options);
  if (!closed.ok() && !inside.empty()) {
    // Automatic features that no layout joins with the loops' corners: the loops alone.
    options.pairs = out.caps.features;
    closed = try_closed_pair(out.caps.source, out.caps.target, options);
    inside.clear();
  }
  out.closed = std::move(closed).take();
  out.inside_features = static_cast<int>(inside.size());
  out.closed.features_automatic = !pairs;
  out.closed.correspondence = std::move(correspondence);
  return out;
}

SurfaceMorph make_open_surface_morph(const CappedPair& caps, const SurfacePair& closed,
                                     const InputMesh& source, const InputMesh& target,
                                     const PriorityControl& control, Interpolation interpolation) {
  SurfaceMorph morph = make_surface_morph(closed, control, interpolation);
  drop_cap_patches(morph, closed, caps, source, target);
  return morph;
}

}  // namespace metamorph
