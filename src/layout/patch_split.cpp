#include "layout/patch_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "mesh/edge_path_search.h"

namespace metamorph {
namespace {

double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double distance_to_segment(const Point2& p, const Point2& a, const Point2& b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double length2 = ux * ux + uy * uy;
  double s = length2 > 0.0 ? ((p.x - a.x) * ux + (p.y - a.y) * uy) / length2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return distance(p, {a.x + s * ux, a.y + s * uy});
}

/// One mesh's half of a split: the three paths and the subpatch of every face (local ids).
struct SideSplit {
  std::array<std::vector<int>, 3> paths;
  std::vector<int> face_subpatch;
};

class SideSplitter {
 public:
  explicit SideSplitter(const EmbeddedPatch& patch) : patch_(patch) {
    const TriangleMesh& mesh = *patch.mesh;
    neighbours_.resize(mesh.num_vertices());
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) {
        const int a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
        auto& faces = edge_faces_[undirected_edge_key(a, b)];
        faces.push_back(f);
        if (faces.size() == 1) neighbours_[a].push_back(b), neighbours_[b].push_back(a);
      }
    double total = 0.0;
    for (const auto& [key, faces] : edge_faces_) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      total += distance(domain(a), domain(b));
    }
    mean_edge_ = std::max(total / std::max<std::size_t>(1, edge_faces_.size()), 1e-300);
  }

  /// The three paths from `feature` to the corners, none through `avoid`; each tether
  /// (vertex, side) is first joined to its old side by a blocked chain, so that the vertex ends
  /// up in the subpatch of that side whatever way the paths bend.
  std::optional<SideSplit> split(int feature, const std::vector<int>& avoid,
                                 const std::vector<std::array<int, 2>>& tethers) const {
    std::vector<char> blocked(patch_.mesh->num_vertices(), 0);
    for (int v : avoid) blocked[v] = 1;
    blocked[feature] = 1;
    for (const auto& [v, side] : tethers) {
      const std::optional<std::vector<int>> chain = trace_to_side(v, side, blocked);
      if (!chain) return std::nullopt;
      for (int u : *chain) blocked[u] = 1;
    }
    // A path can wall a later one off from its corner; the order of tracing decides that.
    std::array<int, 3> order{0, 1, 2};
    do {
      if (std::optional<SideSplit> out = split_in_order(feature, blocked, order)) return out;
    } while (std::next_permutation(order.begin(), order.end()));
    return std::nullopt;
  }

 private:
  std::optional<SideSplit> split_in_order(int feature, std::vector<char> blocked,
                                          const std::array<int, 3>& order) const {
    const BoundaryLayout& boundary = *patch_.boundary;
    SideSplit out;
    for (int c : order) {
      std::optional<std::vector<int>> path = trace(feature, boundary.corner_vertices[c], blocked);
      if (!path) return std::nullopt;
      shortcut(*path);
      for (int v : *path) blocked[v] = 1;
      out.paths[c] = std::move(*path);
    }
    if (!label_subpatches(out) || has_dividing_edge(out, feature)) return std::nullopt;
    return out;
  }

  const Point2& domain(int v) const { return (*patch_.domain)[v]; }

  /// Cheapest edge path from `from` to the corner `to` through free interior vertices; a step
  /// costs its domain length, more the farther it lands from the straight segment.
  std::optional<std::vector<int>> trace(int from, int to, const std::vector<char>& blocked) const {
    const Point2 a = domain(from), b = domain(to);
    return cheapest_path(
        from, [&](int v) { return v == to; }, blocked,
        [&](int v, int u) {
          const double off = distance_to_segment(domain(u), a, b) / mean_edge_;
          return distance(domain(v), domain(u)) * (1.0 + off * off);
        });
  }

  /// Shortest edge path (domain lengths) from `from` through free interior vertices to a
  /// vertex strictly inside old side `side`.
  std::optional<std::vector<int>> trace_to_side(int from, int side,
                                                const std::vector<char>& blocked) const {
    const BoundaryLayout& boundary = *patch_.boundary;
    return cheapest_path(
        from, [&](int v) { return boundary.side_of[v] == side && boundary.corner_index_of[v] < 0; },
        blocked, [&](int v, int u) { return distance(domain(v), domain(u)); });
  }

  /// Dijkstra from `from`; steps into a goal vertex or a free interior vertex.
  template <class IsGoal, class StepCost>
  std::optional<std::vector<int>> cheapest_path(int from, IsGoal is_goal,
                                                const std::vector<char>& blocked,
                                                StepCost step_cost) const {
    const BoundaryLayout& boundary = *patch_.boundary;
    EdgePathSearch search(patch_.mesh->num_vertices());
    search.start(from);
    const int goal = search.run([&](int v) -> const std::vector<int>& { return neighbours_[v]; },
                                [&](int v, int u, double d) {
                                  if (!is_goal(u) && (blocked[u] || boundary.is_boundary(u)))
                                    return EdgePathSearch::kUnreached;
                                  return d + step_cost(v, u) + 1e-12;  // ties: fewer steps
                                },
                                kNoBound, [&](double, int v) { return v != from && is_goal(v); });
    if (goal < 0) return std::nullopt;
    return search.path_to(goal);
  }

  /// Drops the vertices between two path vertices joined by a mesh edge: such an edge would
  /// join two vertices of one straight side of a subpatch (a dividing edge, which collapses in
  /// any convex-combination embedding).
  void shortcut(std::vector<int>& path) const {
    std::unordered_map<int, int> index;
    for (std::size_t i = 0; i < path.size(); ++i) index[path[i]] = static_cast<int>(i);
    std::vector<int> out;
    for (int i = 0; i < static_cast<int>(path.size());) {
      out.push_back(path[i]);
      int next = i + 1;
      for (int u : neighbours_[path[i]])
        if (const auto it = index.find(u); it != index.end()) next = std::max(next, it->second);
      i = next;
    }
    path = std::move(out);
  }

  /// Faces flooded across non-path edges; region c must hold the old side c. False when the
  /// paths do not cut the patch into exactly the three expected subpatches.
  bool label_subpatches(SideSplit& split) const {
    std::unordered_set<std::uint64_t> cut;
    for (const auto& path : split.paths)
      for (std::size_t i = 0; i + 1 < path.size(); ++i)
        cut.insert(undirected_edge_key(path[i], path[i + 1]));
    const TriangleMesh& mesh = *patch_.mesh;
    const BoundaryLayout& boundary = *patch_.boundary;
    std::vector<int>& label = split.face_subpatch;
    label.assign(mesh.num_faces(), -1);
    // Seed each region at a face on its old side: the face holding a loop edge of side c.
    const std::vector<int>& loop = boundary.loop;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int p = loop[i], q = loop[(i + 1) % loop.size()];
      const int side = boundary.side_of[p];
      const auto it = edge_faces_.find(undirected_edge_key(p, q));
      if (it == edge_faces_.end() || it->second.size() != 1) return false;
      const int seed = it->second.front();
      if (label[seed] == side) continue;
      if (label[seed] >= 0) return false;  // two sides in one region
      std::vector<int> stack{seed};
      label[seed] = side;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const int x = mesh.faces[f][k], y = mesh.faces[f][(k + 1) % 3];
          if (cut.contains(undirected_edge_key(x, y))) continue;
          for (int g : edge_faces_.at(undirected_edge_key(x, y))) {
            if (label[g] == side) continue;
            if (label[g] >= 0) return false;
            label[g] = side;
            stack.push_back(g);
          }
        }
      }
    }
    return std::find(label.begin(), label.end(), -1) == label.end();
  }

  /// An interior edge of a subpatch whose two ends lie on one of its three sides.
  bool has_dividing_edge(const SideSplit& split, int feature) const {
    const BoundaryLayout& boundary = *patch_.boundary;
    const int n = patch_.mesh->num_vertices();
    // Bit c: on the closed new path to corner c.
    std::vector<unsigned> on_path(n, 0);
    for (int c = 0; c < 3; ++c)
      for (int v : split.paths[c]) on_path[v] |= 1u << c;
    auto sides_of = [&](int v, int sub) {
      // Subpatch sub: old side sub, the path to corner sub and the path to corner sub + 1.
      unsigned bits = 0;
      if (boundary.on_closed_side(v, sub)) bits |= 1;
      if (on_path[v] & (1u << sub) || v == feature) bits |= 2;
      if (on_path[v] & (1u << ((sub + 1) % 3)) || v == feature) bits |= 4;
      return bits;
    };
    for (const auto& [key, faces] : edge_faces_) {
      if (faces.size() != 2) continue;  // patch boundary
      const int sub = split.face_subpatch[faces[0]];
      if (split.face_subpatch[faces[1]] != sub) continue;  // a new path edge
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      if (sides_of(a, sub) & sides_of(b, sub)) return true;
    }
    return false;
  }

  const EmbeddedPatch& patch_;
  std::vector<std::vector<int>> neighbours_;
  std::unordered_map<std::uint64_t, std::vector<int>> edge_faces_;
  double mean_edge_ = 1.0;
};

std::vector<int> to_global(const std::vector<int>& local, const std::vector<int>& global_of) {
  std::vector<int> out;
  out.reserve(local.size());
  for (int v : local) out.push_back(global_of[v]);
  return out;
}

}  // namespace

std::optional<PatchSplit> plan_patch_split(int patch, const std::array<int, 3>& corners,
                                           const EmbeddedPatch& source, const EmbeddedPatch& target,
                                           int source_feature, int target_feature,
                                           const std::vector<std::array<int, 2>>& other_features) {
  std::vector<int> source_avoid, target_avoid;
  for (const auto& [s, t] : other_features) source_avoid.push_back(s), target_avoid.push_back(t);
  // The target embedding is fold-over free: its straight partition decides which subpatch
  // every other feature goes to; the source paths are then kept from crossing a chain from
  // each source feature to the old side of its target subpatch.
  const std::optional<SideSplit> t = SideSplitter(target).split(target_feature, target_avoid, {});
  if (!t) return std::nullopt;
  // An inside vertex is on no path, so all of its faces are in one subpatch: any one tells.
  auto vertex_subpatch = [](const TriangleMesh& mesh, const SideSplit& split) {
    std::vector<int> out(mesh.num_vertices(), -1);
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int w : mesh.faces[f]) out[w] = split.face_subpatch[f];
    return out;
  };
  const std::vector<int> target_subpatch = vertex_subpatch(*target.mesh, *t);
  std::vector<std::array<int, 2>> tethers;
  for (const auto& [sv, tv] : other_features) tethers.push_back({sv, target_subpatch[tv]});
  const std::optional<SideSplit> s =
      SideSplitter(source).split(source_feature, source_avoid, tethers);
  if (!s) return std::nullopt;
  const std::vector<int> source_subpatch = vertex_subpatch(*source.mesh, *s);
  for (const auto& [sv, tv] : other_features)
    if (source_subpatch[sv] != target_subpatch[tv])
      throw InternalError("patch split: a tethered feature changed subpatch");

  PatchSplit out;
  out.patch = patch;
  out.corners = corners;
  out.feature = {(*source.global_of)[source_feature], (*target.global_of)[target_feature]};
  for (int c = 0; c < 3; ++c) {
    out.source_paths[c] = to_global(s->paths[c], *source.global_of);
    out.target_paths[c] = to_global(t->paths[c], *target.global_of);
  }
  out.source_face_subpatch = s->face_subpatch;
  out.target_face_subpatch = t->face_subpatch;
  return out;
}

void apply_patch_split(PatchLayout& layout, const PatchSplit& split) {
  const int f = static_cast<int>(layout.features.size());
  layout.features.push_back(split.feature);
  for (int c = 0; c < 3; ++c) {
    layout.edges.push_back({f, split.corners[c]});
    layout.source_paths.push_back(split.source_paths[c]);
    layout.target_paths.push_back(split.target_paths[c]);
  }
  const int first_new = static_cast<int>(layout.patches.size());
  const std::array<int, 3> patch_of_subpatch{split.patch, first_new, first_new + 1};
  const auto& k = split.corners;
  layout.patches[split.patch] = {k[0], k[1], f};
  layout.patches.push_back({k[1], k[2], f});
  layout.patches.push_back({k[2], k[0], f});
  auto relabel = [&](std::vector<int>& face_patch, const std::vector<int>& face_subpatch) {
    std::size_t local = 0;
    for (int& p : face_patch) {
      if (p != split.patch) continue;
      if (local >= face_subpatch.size()) throw InternalError("patch split: face count differs");
      p = patch_of_subpatch[face_subpatch[local++]];
    }
    if (local != face_subpatch.size()) throw InternalError("patch split: face count differs");
  };
  relabel(layout.source_face_patch, split.source_face_subpatch);
  relabel(layout.target_face_patch, split.target_face_subpatch);
}

}  // namespace metamorph
