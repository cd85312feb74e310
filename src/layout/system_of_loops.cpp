// Over 500 lines: the greedy loop system, the followed target loops and the refinement of the
// cut disk share the cut surface's state (the cutting itself is layout/cut_mesh.*).
#include "layout/system_of_loops.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "layout/arc_homology.h"
#include "layout/cut_mesh.h"
#include "mesh/edge_path_search.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

constexpr double kUnreached = std::numeric_limits<double>::infinity();

struct Forest {
  std::vector<double> dist;
  std::vector<int> parent, root;
};

using EdgeCost = std::function<double(int, int)>;

/// Dijkstra from several roots at once; `blocked` vertices are never entered.
Forest shortest_forest(const std::vector<std::vector<int>>& adj, const std::vector<int>& sources,
                       const std::vector<char>& blocked, const EdgeCost& cost) {
  const int n = static_cast<int>(adj.size());
  EdgePathSearch search(n);
  std::vector<int> root(n, -1);
  for (int s : sources) {
    search.start(s);
    root[s] = s;
  }
  search.run([&](int u) -> const std::vector<int>& { return adj[u]; },
             [&](int u, int v, double d) {
               return blocked[v] ? EdgePathSearch::kUnreached : d + cost(u, v);
             },
             kNoBound, kNeverStop, [&](int v, int u) { root[v] = root[u]; });
  Forest f{std::move(search.distances()), std::vector<int>(n), std::move(root)};
  for (int v = 0; v < n; ++v) f.parent[v] = search.previous(v);
  return f;
}

/// root, ..., v (the tree path from the root down to v).
std::vector<int> path_from_root(const Forest& f, int v) {
  std::vector<int> path;
  for (; v >= 0; v = f.parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

/// The arc root(a) .. a, b .. root(b) through the non-tree edge (a, b).
std::vector<int> arc_through(const Forest& f, int a, int b) {
  std::vector<int> arc = path_from_root(f, a);
  std::vector<int> back = path_from_root(f, b);
  arc.insert(arc.end(), back.rbegin(), back.rend());
  return arc;
}

/// Per face and side (the edge from corner i to i + 1): the face across it, or -1.
std::vector<std::array<int, 3>> face_neighbours(const TriangleMesh& m, const HalfEdges& he) {
  std::vector<std::array<int, 3>> across(m.faces.size(), {-1, -1, -1});
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      if (const int twin = he.find(m.faces[f][(i + 1) % 3], m.faces[f][i]); twin >= 0)
        across[f][i] = twin / 3;
  return across;
}

/// Whether cutting along `path` (consecutive vertices) leaves every face reachable.
bool connected_without(const TriangleMesh& m, const std::vector<std::array<int, 3>>& across,
                       const std::vector<int>& path, std::vector<int>& seen, int stamp) {
  std::unordered_set<std::uint64_t> cut;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    cut.insert(undirected_edge_key(path[i], path[i + 1]));
  std::vector<int> stack{0};
  seen[0] = stamp;
  int count = 1;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const int g = across[f][i];
      if (g < 0 || seen[g] == stamp) continue;
      if (cut.count(undirected_edge_key(m.faces[f][i], m.faces[f][(i + 1) % 3]))) continue;
      seen[g] = stamp;
      ++count;
      stack.push_back(g);
    }
  }
  return count == m.num_faces();
}

}  // namespace

std::vector<double> guide_factor(const TriangleMesh& mesh, const std::vector<int>& image) {
  const auto adj = vertex_neighbours(mesh);
  double mean = 0.0;
  const auto edges = unique_edges(mesh);
  for (const auto& [a, b] : edges) mean += (mesh.positions[a] - mesh.positions[b]).norm();
  mean /= std::max<std::size_t>(1, edges.size());
  const Forest f =
      shortest_forest(adj, image, std::vector<char>(mesh.num_vertices(), 0),
                      [&](int a, int b) { return (mesh.positions[a] - mesh.positions[b]).norm(); });
  std::vector<double> factor(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    factor[v] = 8.0 * std::min(1.0, f.dist[v] / (4.0 * mean));
  return factor;
}

namespace {

/// Walks `loop` the way `image` (where the followed loop maps, in its order) goes: the vertex
/// nearest the image a quarter along must come before the one nearest three quarters along.
void orient_like(std::vector<int>& loop, const TriangleMesh& mesh, const std::vector<int>& image) {
  auto position_nearest = [&](int q) {
    std::size_t best = 0;
    for (std::size_t i = 1; i + 1 < loop.size(); ++i)
      if ((mesh.positions[loop[i]] - mesh.positions[q]).squaredNorm() <
          (mesh.positions[loop[best]] - mesh.positions[q]).squaredNorm())
        best = i;
    return best;
  };
  if (position_nearest(image[image.size() / 4]) > position_nearest(image[3 * image.size() / 4]))
    std::reverse(loop.begin(), loop.end());
}

/// The first loop: the shortest simple non-separating loop through the base made of two paths
/// of the shortest-path tree and one edge (the shortest loop of the greedy system of
/// Erickson & Whittlesey when it is simple). Nothing when every such loop leaves and comes back
/// through one neighbour of the base.
std::optional<std::vector<int>> first_loop(const TriangleMesh& mesh, int base,
                                           const EdgeCost& cost) {
  const auto adj = vertex_neighbours(mesh);
  const Forest tree = shortest_forest(adj, {base}, std::vector<char>(mesh.num_vertices(), 0), cost);
  // The branch of every vertex: the neighbour of the base its tree path starts with.
  std::vector<int> branch(mesh.num_vertices(), -1);
  std::vector<int> order(mesh.num_vertices());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return tree.dist[a] < tree.dist[b]; });
  const ArcHomology homology(mesh);
  std::vector<std::uint64_t> path_mask(mesh.num_vertices(), 0);
  for (int v : order)
    if (v != base && tree.parent[v] >= 0) {  // unreached (blocked) vertices have no branch
      branch[v] = tree.parent[v] == base ? v : branch[tree.parent[v]];
      path_mask[v] = path_mask[tree.parent[v]] ^ homology.edge_mask(tree.parent[v], v);
    }
  double best = kUnreached;
  std::array<int, 2> edge{-1, -1};
  for (const auto& [a, b] : unique_edges(mesh)) {
    if (tree.parent[a] == b || tree.parent[b] == a) continue;
    if (a != base && b != base && branch[a] == branch[b]) continue;  // not simple
    const double weight = tree.dist[a] + cost(a, b) + tree.dist[b];
    if (weight < best &&
        homology.non_separating(base, base, path_mask[a] ^ homology.edge_mask(a, b) ^ path_mask[b]))
      best = weight, edge = {a, b};
  }
  if (edge[0] < 0) return std::nullopt;
  std::vector<int> loop = path_from_root(tree, edge[0]);
  const std::vector<int> back = path_from_root(tree, edge[1]);
  loop.insert(loop.end(), back.rbegin(), back.rend());
  return loop;
}

}  // namespace

namespace {

std::vector<std::array<int, 2>> base_copies(const CutMesh& cut, const LoopSystem& system,
                                            const HalfEdges& he) {
  std::unordered_map<int, LoopEnd> end_of;  // the loop's neighbours of the base
  for (int j = 0; j < static_cast<int>(system.loops.size()); ++j) {
    const auto& loop = system.loops[j];
    end_of[loop[1]] = 2 * j;
    end_of[loop[loop.size() - 2]] = 2 * j + 1;
  }
  std::vector<std::array<int, 2>> copies;
  for (const Face& face : cut.mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = face[i], b = face[(i + 1) % 3];
      if (cut.original[a] != system.base || he.contains(b, a)) continue;
      const auto it = end_of.find(cut.original[b]);
      copies.push_back({a, it == end_of.end() ? -1 : it->second});
    }
  std::sort(copies.begin(), copies.end());
  return copies;
}

}  // namespace

std::vector<std::array<int, 2>> base_copies(const CutMesh& cut, const LoopSystem& system) {
  return base_copies(cut, system, half_edges(cut.mesh));
}

namespace {

/// Interior edges of the cut disk joining two vertices of one side (between two copies of the
/// base along the boundary, both included): a convex-combination map would lay them along the
/// side (Floater's dividing edges). Edges between different sides are harmless.
std::vector<std::array<int, 2>> dividing_edges(const CutMesh& disk, int base) {
  const MeshTopology topology = analyze_topology(disk.mesh);
  if (topology.boundary_loops.size() != 1) return boundary_chords(disk);
  const std::vector<int>& loop = topology.boundary_loops[0];
  std::size_t first = 0;
  while (first < loop.size() && disk.original[loop[first]] != base) ++first;
  // Per boundary vertex the sides it lies on: a copy of the base ends one side and starts the next.
  std::vector<std::array<int, 2>> sides(disk.mesh.num_vertices(), {-1, -1});
  int side = -1;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int v = loop[(first + k) % loop.size()];
    if (disk.original[v] == base) {
      sides[v][0] = side;
      ++side;
    }
    sides[v][1] = side;
  }
  const int count = side + 1;
  sides[loop[first]][0] = count - 1;  // the first copy also ends the last side
  const HalfEdges he = half_edges(disk.mesh);
  std::vector<std::array<int, 2>> out;
  for (const auto& [a, b] : unique_edges(disk.mesh)) {
    if (sides[a][1] < 0 || sides[b][1] < 0) continue;
    if (!he.contains(a, b) || !he.contains(b, a)) continue;
    const bool shared =
        sides[a][1] == sides[b][1] || sides[a][1] == sides[b][0] ||
        (sides[a][0] >= 0 && (sides[a][0] == sides[b][1] || sides[a][0] == sides[b][0]));
    if (shared) out.push_back({disk.original[a], disk.original[b]});
  }
  return out;
}

/// The neighbours of boundary vertex c counter-clockwise, from the end of its outgoing
/// boundary half-edge to the start of its incoming one.
std::vector<int> spoke_order(const TriangleMesh& m, const HalfEdges& he, int c) {
  int spoke = -1;
  for (const Face& face : m.faces)
    for (int i = 0; i < 3; ++i)
      if (face[i] == c && !he.contains(face[(i + 1) % 3], c)) spoke = face[(i + 1) % 3];
  std::vector<int> spokes;
  while (spoke >= 0 && spokes.size() <= m.faces.size()) {
    spokes.push_back(spoke);
    const int corner = he.find(c, spoke);
    if (corner < 0) break;
    spoke = m.faces[corner / 3][(corner % 3 + 2) % 3];
  }
  return spokes;
}

struct LoopCandidate {
  double weight;
  int a, b;
};

bool lighter(const LoopCandidate& x, const LoopCandidate& y) {
  return x.weight != y.weight ? x.weight < y.weight : x.a < y.a;
}

/// The search for one arc on a cut surface: the copies of the base it may start from (with
/// `follow`, the two the followed arc joins) and the shortest-path forest rooted at them.
struct ArcSearch {
  ArcSearch(const CutMesh& cut, const LoopSystem& system, const std::array<int, 3>* followed,
            const EdgeCost& base)
      : m(cut.mesh),
        he(half_edges(m)),
        boundary(boundary_vertices(m, he)),
        copies(base_copies(cut, system, he)),
        follow(followed),
        adj(vertex_neighbours(m)),
        base_cost(base) {
    for (const auto& [v, label] : copies)
      if (!follow || label == (*follow)[0] || label == (*follow)[1]) sources.push_back(v);
    if (follow && sources.size() != ((*follow)[0] == (*follow)[1] ? 1u : 2u))
      throw InternalError("the followed arc's sectors are not on this cut surface");
    blocked = boundary;
    for (int s : sources) blocked[s] = 0;
    // Paths pay double beside a cut: an arc hugging an earlier loop leaves a strip without
    // vertices between them, which a later arc cannot cross without Steiner vertices.
    beside.assign(m.num_vertices(), 0);
    for (int v = 0; v < m.num_vertices(); ++v)
      for (int w : adj[v]) beside[v] |= boundary[w] && !boundary[v];
    forest = shortest_forest(adj, sources, blocked, cost_function());
  }

  double cost(int a, int b) const {
    return base_cost(a, b) * (1.0 + 0.5 * (beside[a] + beside[b]));
  }
  EdgeCost cost_function() const {
    return [this](int a, int b) { return cost(a, b); };
  }
  int label_of(int v) const {
    for (const auto& [copy, label] : copies)
      if (copy == v) return label;
    return -1;
  }

  const TriangleMesh& m;
  HalfEdges he;
  std::vector<char> boundary;
  std::vector<std::array<int, 2>> copies;
  const std::array<int, 3>* follow;
  std::vector<std::vector<int>> adj;
  const EdgeCost& base_cost;
  std::vector<int> sources;
  std::vector<char> blocked, beside;
  Forest forest;
};

/// The non-separating arcs through one non-tree edge each, cheapest first: simple ones (of the
/// kind the followed arc is, between two copies or back to one) and lassos (whose two tree
/// paths share a stick out to a handle).
void arc_candidates(const ArcSearch& search, std::vector<LoopCandidate>& simple,
                    std::vector<LoopCandidate>& lassos) {
  const Forest& forest = search.forest;
  const int n = search.m.num_vertices();
  // The branch of every reached vertex: the first vertex after its root on its tree path. An
  // arc may come back to the copy it left (a loop within one sector) if it leaves and returns
  // through different branches, so that it is simple; a region of the forest can hold a whole
  // handle, and then no arc between two regions goes around it.
  std::vector<int> branch(n, -1), order;
  for (int v = 0; v < n; ++v)
    if (forest.root[v] >= 0) order.push_back(v);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return forest.dist[x] < forest.dist[y]; });
  for (int v : order)
    if (forest.parent[v] >= 0)
      branch[v] = forest.parent[v] == forest.root[v] ? v : branch[forest.parent[v]];
  // The homology mask of every tree path from its root, so each candidate costs O(1).
  const ArcHomology homology(search.m);
  std::vector<std::uint64_t> path_mask(n, 0);
  for (int v : order)
    if (forest.parent[v] >= 0)
      path_mask[v] = path_mask[forest.parent[v]] ^ homology.edge_mask(forest.parent[v], v);
  const std::vector<char>& boundary = search.boundary;
  const std::array<int, 3>* follow = search.follow;
  for (const auto& [a, b] : unique_edges(search.m)) {
    if (forest.root[a] < 0 || forest.root[b] < 0 || (boundary[a] && boundary[b])) continue;
    if (forest.parent[a] == b || forest.parent[b] == a) continue;
    const bool two_copies = forest.root[a] != forest.root[b];
    const bool is_simple = two_copies || boundary[a] || boundary[b] || branch[a] != branch[b];
    const std::uint64_t mask = path_mask[a] ^ homology.edge_mask(a, b) ^ path_mask[b];
    if (!homology.non_separating(forest.root[a], forest.root[b], mask)) continue;
    const LoopCandidate c{forest.dist[a] + search.cost(a, b) + forest.dist[b], a, b};
    if (is_simple && (!follow || two_copies == ((*follow)[0] != (*follow)[1])))
      simple.push_back(c);
    else if (!is_simple)
      lassos.push_back(c);
  }
  std::sort(simple.begin(), simple.end(), lighter);
  std::sort(lassos.begin(), lassos.end(), lighter);
}

/// A lasso (a stick out to a handle and a cycle around it, the stick walked twice) made simple:
/// out along the stick and round the cycle, then back to a copy by another way, avoiding both.
/// Empty when there is no other way back.
std::vector<int> rerouted(const ArcSearch& search, const LoopCandidate& c) {
  const Forest& forest = search.forest;
  const std::array<int, 3>* follow = search.follow;
  if (follow && search.label_of(forest.root[c.a]) != (*follow)[0]) return {};
  std::vector<int> arc = path_from_root(forest, c.a);
  const std::vector<int> other = path_from_root(forest, c.b);
  std::size_t fork = 0;  // the last vertex the two tree paths share
  while (fork + 1 < arc.size() && fork + 1 < other.size() && arc[fork + 1] == other[fork + 1])
    ++fork;
  for (std::size_t i = other.size() - 1; i > fork; --i) arc.push_back(other[i]);
  std::vector<char> avoid = search.blocked;
  for (int v : arc) avoid[v] = 1;
  std::vector<int> ends;  // the copies the arc may come back to
  for (const auto& [copy, label] : search.copies)
    if (!follow || label == (*follow)[1]) ends.push_back(copy);
  for (int e : ends) avoid[e] = 0;
  avoid[arc.back()] = 0;
  const Forest back = shortest_forest(search.adj, {arc.back()}, avoid, search.cost_function());
  int best = -1;
  for (int e : ends)
    if (back.root[e] >= 0 && e != arc.back() && (best < 0 || back.dist[e] < back.dist[best]))
      best = e;
  if (best < 0) return {};
  const std::vector<int> way = path_from_root(back, best);
  arc.insert(arc.end(), way.begin() + 1, way.end());
  return arc;
}

/// Following between two copies: the cheapest path from one to the other, which the guide
/// keeps near the image of the followed arc (the forest's arcs through one edge need not go
/// around the handle that the image goes around). Empty otherwise.
std::vector<int> direct_arc(const ArcSearch& search) {
  const std::vector<int>& sources = search.sources;
  if (!search.follow || sources.size() != 2) return {};
  const int from = search.label_of(sources[0]) == (*search.follow)[0] ? sources[0] : sources[1];
  const int to = from == sources[0] ? sources[1] : sources[0];
  const Forest single = shortest_forest(search.adj, {from}, search.blocked, search.cost_function());
  return single.root[to] >= 0 ? path_from_root(single, to) : std::vector<int>{};
}

/// Appends `arc` to `system`, walked as the followed arc is (from its first sector, and for an
/// arc back to its own sector the same way round: which of its ends comes first
/// counter-clockwise in the sector).
void record_arc(const ArcSearch& search, const CutMesh& cut, std::vector<int> arc,
                LoopSystem& system) {
  const std::array<int, 3>* follow = search.follow;
  if (follow && search.label_of(arc.front()) != (*follow)[0]) std::reverse(arc.begin(), arc.end());
  int out_first = -1;
  if (arc.front() == arc.back()) {
    const std::vector<int> spokes = spoke_order(search.m, search.he, arc.front());
    const auto out = std::find(spokes.begin(), spokes.end(), arc[1]);
    const auto in = std::find(spokes.begin(), spokes.end(), arc[arc.size() - 2]);
    out_first = out < in ? 1 : 0;
    if (follow && out_first != (*follow)[2]) {
      std::reverse(arc.begin(), arc.end());
      out_first = 1 - out_first;
    }
  }
  system.arcs.push_back({search.label_of(arc.front()), search.label_of(arc.back()), out_first});
  std::vector<int> loop;
  for (int v : arc) loop.push_back(cut.original[v]);
  system.loops.push_back(std::move(loop));
}

/// Loop k + 1 as an arc between two copies of the base through the cut surface (see the file
/// comment); appended to `system` (its mesh vertices and the sectors it joins). False when no
/// arc keeps the surface connected.
bool next_arc(const CutMesh& cut, LoopSystem& system, int k, const LoopSystemOptions& options,
              const EdgeCost& base_cost) {
  const ArcSearch search(cut, system, options.follow ? &options.follow->arcs[k - 1] : nullptr,
                         base_cost);
  std::vector<LoopCandidate> candidates, lassos;
  arc_candidates(search, candidates, lassos);
  std::vector<int> direct = direct_arc(search);
  const std::size_t first = direct.empty() ? 0 : 1;
  const auto across = face_neighbours(search.m, search.he);
  std::vector<int> seen(search.m.num_faces(), 0);
  int stamp = 0;
  constexpr std::size_t kLassoTries = 16;
  const std::size_t simple_count = first + candidates.size();
  const std::size_t total = simple_count + std::min(kLassoTries, lassos.size());
  for (std::size_t next = 0; next < total; ++next) {
    std::vector<int> arc =
        next < first ? std::move(direct)
        : next < simple_count
            ? arc_through(search.forest, candidates[next - first].a, candidates[next - first].b)
            : rerouted(search, lassos[next - simple_count]);
    if (arc.size() < 3) continue;
    // The masks decide; the flood fill confirms (and checks the direct path, which has none).
    if (!connected_without(search.m, across, arc, seen, ++stamp)) continue;
    record_arc(search, cut, std::move(arc), system);
    return true;
  }
  return false;
}

/// The edges opposite the base in its faces, except edges of the loops, and except edges from a
/// loop vertex to a Steiner vertex (id >= `first_steiner`): splitting those round after round
/// stacks a ladder of vertices each joined to the base and to the loop's end, which in the cut
/// disk lies between a corner and its neighbour on one side, and a convex-combination map
/// squeezes it geometrically (by about 0.27 a rung) below double precision: the genus-5 disks
/// that folded over.
std::vector<std::array<int, 2>> ring_edges(const TriangleMesh& mesh, int base,
                                           const std::vector<std::vector<int>>& loops,
                                           int first_steiner) {
  std::unordered_set<std::uint64_t> used;
  std::unordered_set<int> on_loop;
  for (const auto& loop : loops) {
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
      used.insert(undirected_edge_key(loop[i], loop[i + 1]));
    on_loop.insert(loop.begin(), loop.end());
  }
  std::vector<std::array<int, 2>> ring;
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = f[(i + 1) % 3], b = f[(i + 2) % 3];
      if (f[i] != base || used.count(undirected_edge_key(a, b))) continue;
      if ((on_loop.count(a) && b >= first_steiner) || (on_loop.count(b) && a >= first_steiner))
        continue;
      ring.push_back({std::min(a, b), std::max(a, b)});
    }
  return ring;
}

/// The polygon schema of the cut disk: its corners (the copies of the base along \p boundary,
/// starting at the copy that the first loop's first end bounds) and the word of loop sides
/// between them.
/// \throw InternalError when the disk is not a 4g-gon.
void read_polygon_schema(LoopSystem& system, std::vector<int> boundary) {
  const int base = system.base;
  const auto copies = base_copies(system.disk, system);
  const auto first = std::find_if(copies.begin(), copies.end(),
                                  [](const std::array<int, 2>& c) { return c[1] == 0; });
  std::rotate(boundary.begin(), std::find(boundary.begin(), boundary.end(), (*first)[0]),
              boundary.end());
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    if (system.disk.original[boundary[i]] != base) continue;
    system.corners.push_back(boundary[i]);
    const int next = system.disk.original[boundary[(i + 1) % boundary.size()]];
    for (int j = 0; j < static_cast<int>(system.loops.size()); ++j) {
      const auto& loop = system.loops[j];
      if (loop[1] == next) system.word.push_back({j, 1});
      if (loop[loop.size() - 2] == next) system.word.push_back({j, -1});
    }
  }
  if (system.word.size() != 2 * system.loops.size() || system.corners.size() != system.word.size())
    throw InternalError("the cut disk is not a 4g-gon");
}

}  // namespace

namespace {

/// The loop search's edge costs: lengths, weighted by loop k's guide (how far an edge is from
/// its image on the other mesh) when the loops follow images, infinite at blocked vertices.
class LoopCosts {
 public:
  LoopCosts(const TriangleMesh& mesh, const LoopSystemOptions& options)
      : mesh_(mesh), options_(options) {
    refresh();
  }
  /// The guides again, after the mesh gained Steiner vertices.
  void refresh() {
    factors_.clear();
    if (options_.follow)
      for (const auto& image : options_.images) factors_.push_back(guide_factor(mesh_, image));
  }
  bool guided() const { return !factors_.empty(); }
  /// Loop `loop`'s costs on `m` (the mesh or a cut of it; `original`: its vertices' ids on the
  /// mesh); loop -1: plain lengths. The cost refers to m and original: they must outlive it.
  EdgeCost for_loop(int loop, const std::vector<int>& original, const TriangleMesh& m) const {
    const std::vector<double>* factor =
        loop >= 0 && loop < static_cast<int>(factors_.size()) ? &factors_[loop] : nullptr;
    const std::vector<char>& blocked = options_.blocked;
    return [&m, &original, factor, &blocked](int a, int b) {
      auto is_blocked = [&](int v) {
        return original[v] < static_cast<int>(blocked.size()) && blocked[original[v]];
      };
      if (is_blocked(a) || is_blocked(b)) return kUnreached;
      const double length = (m.positions[a] - m.positions[b]).norm();
      if (!factor) return length;
      return length * (1.0 + 0.5 * ((*factor)[original[a]] + (*factor)[original[b]]));
    };
  }

 private:
  const TriangleMesh& mesh_;
  const LoopSystemOptions& options_;
  std::vector<std::vector<double>> factors_;  ///< per loop its guide factor per vertex
};

/// The first loop through the base, after up to two rounds of splitting the base's ring edges
/// (more neighbours give the loops more ways to leave the base).
Status add_first_loop(TriangleMesh& mesh, LoopSystem& system, int first_steiner, LoopCosts& costs,
                      const std::filesystem::path& file) {
  const int base = system.base;
  for (int round = 0;; ++round) {
    const CutMesh whole = uncut(mesh);
    std::optional<std::vector<int>> loop =
        first_loop(mesh, base, costs.for_loop(0, whole.original, mesh));
    // A guide that passes beside the base makes every cheap loop a lasso (one stick out to the
    // guide and back): then the first loop is the shortest, walked the way its image goes.
    if (!loop && costs.guided())
      loop = first_loop(mesh, base, costs.for_loop(-1, whole.original, mesh));
    if (loop) {
      system.loops.push_back(std::move(*loop));
      return std::nullopt;
    }
    if (round == 2)
      return Failure{file, "no simple non-separating loop through vertex " + std::to_string(base) +
                               " (every shortest one leaves it and "
                               "comes back through the same neighbour)"};
    system.steiner_vertices += split_edges(mesh, ring_edges(mesh, base, {}, first_steiner));
    costs.refresh();
  }
}

/// Loop k (k >= 1): an arc on the surface cut along the loops so far, after rounds of splitting
/// the thin places that keep one from starting or the cut surface connected.
Status add_loop(TriangleMesh& mesh, LoopSystem& system, int k, int first_steiner, int steiner_limit,
                const LoopSystemOptions& options, LoopCosts& costs,
                const std::filesystem::path& file) {
  const int base = system.base;
  for (int round = 0;; ++round) {
    const CutMesh cut = cut_along(mesh, system.loops);
    if (next_arc(cut, system, k, options, costs.for_loop(k, cut.original, cut.mesh)))
      return std::nullopt;
    // Near the copies of the base first (a sector without an inner vertex cannot start an
    // arc), then wider, then everywhere.
    auto thin = boundary_chords(cut, base, round == 0 ? 1 : 4);
    if (round < 2) {
      // A sector with one inner neighbour of the base cannot hold an arc back to itself:
      // more neighbours (the base's ring edges that no loop uses).
      const auto ring = ring_edges(mesh, base, system.loops, first_steiner);
      thin.insert(thin.end(), ring.begin(), ring.end());
    }
    if (thin.empty() || round >= 2) thin = boundary_chords(cut);
    if (round >= options.refinement_rounds || thin.empty())
      return Failure{file, "no loop " + std::to_string(k + 1) + " through vertex " +
                               std::to_string(base) + " keeps the cut surface connected"};
    system.steiner_vertices += split_edges(mesh, thin);
    if (system.steiner_vertices > steiner_limit)
      return Failure{file, "the loops through vertex " + std::to_string(base) + " need more than " +
                               std::to_string(steiner_limit) + " Steiner vertices (at loop " +
                               std::to_string(k + 1) + ")"};
    costs.refresh();
  }
}

}  // namespace

Outcome<LoopSystem> find_system_of_loops(TriangleMesh& mesh, int genus, int base,
                                         const LoopSystemOptions& options,
                                         const std::filesystem::path& file) {
  LoopSystem system;
  system.base = base;
  const int first_steiner = mesh.num_vertices();
  const int steiner_limit =
      options.max_steiner_vertices > 0 ? options.max_steiner_vertices : 2 * mesh.num_vertices();
  LoopCosts costs(mesh, options);
  if (Status failure = add_first_loop(mesh, system, first_steiner, costs, file)) return *failure;
  if (options.follow && !options.images.empty())
    orient_like(system.loops[0], mesh, options.images[0]);
  for (int k = 1; k < 2 * genus; ++k)
    if (Status failure =
            add_loop(mesh, system, k, first_steiner, steiner_limit, options, costs, file))
      return *failure;
  // Dividing edges of the disk: one round of splits removes them all (a midpoint is inside).
  system.steiner_vertices += split_edges(mesh, dividing_edges(cut_along(mesh, system.loops), base));
  CutMesh cut = cut_along(mesh, system.loops);
  const MeshTopology topology = analyze_topology(cut.mesh);
  if (topology.boundary_loops.size() != 1 || topology.genus != 0)
    throw InternalError("the loops did not cut the surface into a disk");
  system.disk = std::move(cut);
  read_polygon_schema(system, topology.boundary_loops[0]);
  return system;
}

}  // namespace metamorph
