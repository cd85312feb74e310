#include "layout/layout_side.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace metamorph::layout_internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCrowdingPenalty = 3.0;  // extra cost of a step next to an accepted path

double surface_area(const TriangleMesh& m) {
  double area = 0.0;
  for (const Face& f : m.faces)
    area +=
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
  return area;
}

}  // namespace

MeshSide::MeshSide(const PatchLayoutInput& input, std::vector<int> feature_vertices,
                   std::vector<int> avoided_vertices)
    : mesh_(input.mesh),
      file_(input.file),
      feature_vertex_(std::move(feature_vertices)),
      avoided_vertices_(std::move(avoided_vertices)) {
  scale_ = std::sqrt(std::max(surface_area(*mesh_), 1e-300));
  rebuild();
}

void MeshSide::rebuild() {
  rings_ = VertexRings(*mesh_);
  const int n = mesh_->num_vertices();
  flags_.assign(n, 0);
  for (int v : feature_vertex_) flags_[v] |= kBlocked;
  for (int v : avoided_vertices_) flags_[v] |= kAvoided;
  for (const auto& p : paths_) {
    for (int v : p) flags_[v] |= kBlocked;
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
      for (int u : rings_.ring(p[i])) flags_[u] |= kCrowded;
  }
  step_length_.resize(rings_.entries());
  for (int v = 0; v < n; ++v) {
    const std::span<const int> r = rings_.ring(v);
    for (std::size_t i = 0; i < r.size(); ++i)
      step_length_[rings_.offset(v) + i] = (position(r[i]) - position(v)).norm();
  }
  search_ = EdgePathSearch(n);
  vertex_faces_ = vertex_faces(*mesh_);
  faces_since_rebuild_.clear();
}

int MeshSide::first_step_position(int f, int e) const {
  const std::vector<int>& p = paths_[e];
  const int a = feature_vertex_[f];
  const int next = p.front() == a ? p[1] : p[p.size() - 2];
  return rings_.position_in_ring(a, next);
}

int MeshSide::wedge_of(int f, int u, const std::vector<int>& edges_at_f) const {
  if (edges_at_f.empty()) return -1;
  const int q = rings_.position_in_ring(feature_vertex_[f], u);
  int best = -1, best_pos = -1, last = -1, last_pos = -1;
  for (int e : edges_at_f) {
    const int pos = first_step_position(f, e);
    if (pos == q) return kOnPath;
    if (pos < q && pos > best_pos) best = e, best_pos = pos;
    if (pos > last_pos) last = e, last_pos = pos;
  }
  return best >= 0 ? best : last;
}

bool MeshSide::keeps_room(int f, int u, const std::vector<int>& edges_at_f, bool before,
                          bool after) const {
  if ((!before && !after) || edges_at_f.empty()) return true;
  const int a = feature_vertex_[f];
  const std::span<const int> r = rings_.ring(a);
  const int n = static_cast<int>(r.size());
  const int q = rings_.position_in_ring(a, u);
  std::vector<char> bound(n, 0);
  for (int e : edges_at_f) bound[first_step_position(f, e)] = 1;
  auto free_towards = [&](int step) {
    for (int i = 1; i < n; ++i) {
      const int k = ((q + step * i) % n + n) % n;
      if (bound[k]) return false;
      if (!is_blocked(r[k])) return true;
    }
    return false;
  };
  return (!before || free_towards(-1)) && (!after || free_towards(+1));
}

std::vector<int> MeshSide::sorted_edges(int f, std::vector<int> edges_at_f) const {
  std::sort(edges_at_f.begin(), edges_at_f.end(),
            [&](int x, int y) { return first_step_position(f, x) < first_step_position(f, y); });
  return edges_at_f;
}

std::optional<std::vector<int>> MeshSide::trace(int fa, int wa, int fb, int wb,
                                                const std::vector<std::vector<int>>& edges_at,
                                                double* length, const Room& room) {
  const int a = feature_vertex_[fa], b = feature_vertex_[fb];
  auto leaves_ok = [&](int u) {
    return (wa == kAnyWedge || wedge_of(fa, u, edges_at[fa]) == wa) &&
           keeps_room(fa, u, edges_at[fa], room.before_a, room.after_a);
  };
  auto enters_ok = [&](int u) {
    return (wb == kAnyWedge || wedge_of(fb, u, edges_at[fb]) == wb) &&
           keeps_room(fb, u, edges_at[fb], room.before_b, room.after_b);
  };
  // The path's first step goes to a free ring vertex of a that may be left to (or straight to
  // b), its last step comes from a free ring vertex of b that may enter it (or from a): when
  // a ring has none, no path exists, and answering that from the rings spares a search of the
  // whole region (a wedge without free vertices, or one whose room rule rejects them all).
  auto can_pass = [&](int f, int other, const auto& ok) {
    for (int u : rings_.ring(feature_vertex_[f]))
      if ((!(flags_[u] & (kBlocked | kAvoided)) || u == other) && ok(u)) return true;
    return false;
  };
  if (!can_pass(fa, b, leaves_ok) || !can_pass(fb, a, enters_ok)) return std::nullopt;
  search_.reset();
  // A* with the straight-line distance to b: a lower bound of every remaining step cost
  // (steps are at least their length), so the first time b's bound is reached it is exact.
  // b itself is never queued: the search records the best way into it.
  const Vec3 goal = position(b);
  auto bound = [&](int v) { return (position(v) - goal).norm(); };
  auto neighbours = [&](int v) { return rings_.ring(v); };
  double best = kInf;
  int best_last = -1;
  // step_cost from the stored step lengths (the same products, so the same paths).
  auto cost = [&](int v, int u, int i) {
    const double step = step_length_[rings_.offset(v) + i];
    return u != b && (flags_[u] & kCrowded) ? step * (1.0 + kCrowdingPenalty) : step;
  };
  search_.expand(
      a, 0.0, neighbours,
      [&](int, int u, double d, int i) {
        const double du = d + cost(a, u, i);
        if (u == b) {
          if (leaves_ok(b) && enters_ok(a) && !path_edges_.contains(undirected_edge_key(a, b)) &&
              du < best)
            best = du, best_last = a;
          return kInf;
        }
        return (flags_[u] & (kBlocked | kAvoided)) || !leaves_ok(u) ? kInf : du;
      },
      bound);
  search_.run(
      neighbours,
      [&](int v, int u, double d, int i) {
        const double du = d + cost(v, u, i);
        if (u == b) {
          if (du < best && enters_ok(v)) best = du, best_last = v;
          return kInf;
        }
        return flags_[u] & (kBlocked | kAvoided) ? kInf : du;
      },
      bound, [&](double key, int) { return key >= best; });
  if (best_last < 0) return std::nullopt;
  std::vector<int> path{b};
  for (int v = best_last; v != a; v = search_.previous(v)) path.push_back(v);
  path.push_back(a);
  std::reverse(path.begin(), path.end());
  if (length) *length = best;
  return path;
}

double MeshSide::step_cost(int v, int u, int b) const {
  const double length = (position(u) - position(v)).norm();
  return u != b && (flags_[u] & kCrowded) ? length * (1.0 + kCrowdingPenalty) : length;
}

bool MeshSide::still_free(const std::vector<int>& path) const {
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    if (is_blocked(path[i])) return false;
  return path.size() > 2 || !path_edges_.contains(undirected_edge_key(path[0], path[1]));
}

void MeshSide::accept(std::vector<int> path) {
  for (int v : path) flags_[v] |= kBlocked;
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    for (int u : rings_.ring(path[i])) flags_[u] |= kCrowded;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    path_edges_.insert(undirected_edge_key(path[i], path[i + 1]));
  paths_.push_back(std::move(path));
}

std::array<int, 3> MeshSide::wedge_face(int f, int e) const {
  const int a = feature_vertex_[f];
  const std::span<const int> r = rings_.ring(a);
  const int pos = e < 0 ? 0 : first_step_position(f, e);
  return {a, r[pos], r[(pos + 1) % r.size()]};
}

int MeshSide::face_of_directed(int p, int q) const {
  auto holds = [&](int f) {
    const Face& face = mesh_->faces[f];
    for (int i = 0; i < 3; ++i)
      if (face[i] == p && face[(i + 1) % 3] == q) return true;
    return false;
  };
  if (p + 1 < static_cast<int>(vertex_faces_.offsets.size())) {
    // The rings' face after q (as of the last rebuild) holds p -> q unless a split changed it;
    // a directed edge lies in one face only, so a hit is the answer the scan would give.
    if (const int i = rings_.position_in_ring(p, q); i >= 0 && holds(rings_.ring_face(p, i)))
      return rings_.ring_face(p, i);
    for (int i = vertex_faces_.offsets[p]; i < vertex_faces_.offsets[p + 1]; ++i)
      if (holds(vertex_faces_.faces[i])) return vertex_faces_.faces[i];
  }
  if (const auto it = faces_since_rebuild_.find(p); it != faces_since_rebuild_.end())
    for (int f : it->second)
      if (holds(f)) return f;
  return -1;
}

int MeshSide::find_face(const std::array<int, 3>& corners) const {
  const int f = face_of_directed(corners[0], corners[1]);
  return f >= 0 && std::count(mesh_->faces[f].begin(), mesh_->faces[f].end(), corners[2]) ? f : -1;
}

std::vector<int> MeshSide::region_faces(int seed_face, std::vector<int>& label, int id) const {
  std::vector<int> out{seed_face}, stack{seed_face};
  label[seed_face] = id;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    const Face& face = mesh_->faces[f];
    for (int i = 0; i < 3; ++i) {
      const int p = face[i], q = face[(i + 1) % 3];
      if (is_path_edge(p, q)) continue;
      const int g = face_of_directed(q, p);
      if (g >= 0 && label[g] < 0) {
        label[g] = id;
        out.push_back(g);
        stack.push_back(g);
      }
    }
  }
  return out;
}

void MeshSide::split_edge(int p, int q) {
  TriangleMesh& m = *mesh_;
  const int f = face_of_directed(p, q), g = face_of_directed(q, p);
  if (f < 0 || g < 0) throw InternalError("patch layout: split of a missing edge");
  const int f2 = m.num_faces(), g2 = f2 + 1;
  split_edge_at_midpoint(m, f, g, p, q);
  for (int face : {f, g, f2, g2})
    for (int v : m.faces[face]) faces_since_rebuild_[v].push_back(face);
  ++steiner_;
}

std::vector<char> MeshSide::reachable_from(int f, int e, const std::vector<int>& edges_at_f) const {
  std::vector<char> reached(mesh_->num_vertices(), 0);
  std::vector<int> stack;
  const int a = feature_vertex_[f];
  for (int u : rings_.ring(a))
    if (!is_blocked(u) && wedge_of(f, u, edges_at_f) == e) reached[u] = 1, stack.push_back(u);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int u : rings_.ring(v))
      if (!is_blocked(u) && !reached[u]) reached[u] = 1, stack.push_back(u);
  }
  return reached;
}

std::vector<std::array<int, 2>> MeshSide::chords_facing(const std::vector<char>& reached) const {
  std::vector<std::array<int, 2>> out;
  for (const Face& face : mesh_->faces)
    for (int i = 0; i < 3; ++i) {
      const int p = face[i], q = face[(i + 1) % 3], x = face[(i + 2) % 3];
      if (reached[x] && is_blocked(p) && is_blocked(q) && !is_path_edge(p, q) && (x != p && x != q))
        out.push_back({p, q});
    }
  return out;
}

void MeshSide::split_edges(const std::vector<std::array<int, 2>>& ends) {
  if (ends.empty()) return;
  for (const auto& [p, q] : ends) split_edge(p, q);
  rebuild();
}

}  // namespace metamorph::layout_internal
