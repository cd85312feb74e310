// Over 500 lines: the layout builder's phases (spanning tree, face filling, refinement, the
// patch labels) work on one shared state, LayoutBuilder; its mesh side is layout/layout_side.*.
#include "layout/patch_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "core/parallel.h"
#include "layout/layout_side.h"
#include "layout/mesh_paths.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

using layout_internal::kAnyWedge;
using layout_internal::kOnPath;
using layout_internal::MeshSide;
using layout_internal::Room;

struct Corner {
  int feature;
  int edge;  ///< the wedge after this layout edge (counter-clockwise)
  bool operator<(const Corner& o) const {
    return feature != o.feature ? feature < o.feature : edge < o.edge;
  }
  bool operator==(const Corner& o) const = default;
};

struct PathCandidate {
  double key;
  Corner from, to;  ///< for tree candidates the edges are kAnyWedge
  bool exact = false;
  std::vector<int> source_path, target_path;
  bool operator>(const PathCandidate& o) const { return key > o.key; }
};

PathCandidate candidate(double key, Corner from, Corner to) {
  PathCandidate c;
  c.key = key;
  c.from = from;
  c.to = to;
  return c;
}

class LayoutBuilder {
 public:
  LayoutBuilder(const PatchLayoutInput& source, const PatchLayoutInput& target,
                const std::vector<VertexPair>& features, const PatchLayoutOptions& options)
      : options_(options),
        features_(features),
        k_(static_cast<int>(features.size())),
        sides_{MeshSide(source, feature_list(features, true), options.avoid_source),
               MeshSide(target, feature_list(features, false), options.avoid_target)},
        edges_at_(k_),
        trace_in_parallel_(options.threads != 1 &&
                           std::min(source.mesh->num_vertices(), target.mesh->num_vertices()) >=
                               options.parallel_trace_from) {
    if (!options.required_patches.empty()) read_required_rotation();
  }

  Outcome<PatchLayout> run() {
    if (Status failed = build_tree()) return std::move(*failed);
    if (Status failed = fill_faces()) return std::move(*failed);
    return finish();
  }

 private:
  static std::vector<int> feature_list(const std::vector<VertexPair>& pairs, bool source) {
    std::vector<int> out;
    for (const VertexPair& p : pairs) out.push_back(source ? p.source : p.target);
    return out;
  }

  std::string feature_name(int f) const { return describe_pair(f, features_[f]); }
  const fs::path& message_file() const {
    return options_.required_patches.empty() ? options_.pairs_file : options_.required_file;
  }

  bool adjacent(int a, int b) const {
    for (int e : edges_at_[a])
      if (edges_[e][0] == b || edges_[e][1] == b) return true;
    if (options_.feature_class.empty()) return false;
    // Copies of features of a glued surface: adjacent there (see feature_class).
    const int ca = glued(a), cb = glued(b);
    if (ca == cb) return true;
    for (const auto& [p, q] : edges_)
      if ((glued(p) == ca && glued(q) == cb) || (glued(p) == cb && glued(q) == ca)) return true;
    return false;
  }
  /// The feature of the glued surface that f is a copy of (distinct ids for own features).
  int glued(int f) const {
    const int c = options_.feature_class[f];
    return c >= 0 ? c : -1 - f;
  }

  double lower_bound(int a, int b) const {
    double key = 0.0;
    for (const MeshSide& s : sides_)
      key += (s.position(s.feature_vertex(a)) - s.position(s.feature_vertex(b))).norm() / s.scale();
    return key;
  }

  void accept(int a, int b, std::vector<int> source_path, std::vector<int> target_path) {
    const int e = static_cast<int>(edges_.size());
    edges_.push_back({a, b});
    sides_[0].accept(std::move(source_path));
    sides_[1].accept(std::move(target_path));
    edges_at_[a].push_back(e);
    edges_at_[b].push_back(e);
  }

  // --layout: the prescribed neighbours of each feature, counter-clockwise.
  void read_required_rotation() {
    const auto& tris = options_.required_patches;
    const fs::path& file = options_.required_file;
    if (static_cast<int>(tris.size()) != 2 * k_ - 4)
      throw InputError(
          file, std::to_string(tris.size()) + " triangles for " + std::to_string(k_) +
                    " features; a triangulated sphere has 2k - 4 = " + std::to_string(2 * k_ - 4));
    std::map<std::pair<int, int>, int> directed;  // (a, b) -> the third corner
    for (const auto& t : tris)
      for (int i = 0; i < 3; ++i)
        if (!directed.insert({{t[i], t[(i + 1) % 3]}, t[(i + 2) % 3]}).second)
          throw InputError(file, "the layout edge " + std::to_string(t[i]) + "-" +
                                     std::to_string(t[(i + 1) % 3]) +
                                     " appears twice in one direction (triangles must be listed "
                                     "consistently counter-clockwise)");
    for (const auto& [ab, c] : directed)
      if (!directed.contains({ab.second, ab.first}))
        throw InputError(file, "the layout edge " + std::to_string(ab.first) + "-" +
                                   std::to_string(ab.second) +
                                   " borders only one triangle (the layout must close)");
    required_ring_.assign(k_, {});
    for (int f = 0; f < k_; ++f) {
      int start = -1;
      for (const auto& [ab, c] : directed)
        if (ab.first == f) {
          start = ab.second;
          break;
        }
      if (start < 0) throw InputError(file, "feature " + feature_name(f) + " is in no triangle");
      int current = start;
      do {
        required_ring_[f].push_back(current);
        current = directed.at({f, current});  // (f, current, next) is counter-clockwise
      } while (current != start && required_ring_[f].size() <= static_cast<std::size_t>(k_));
      if (current != start)
        throw InputError(file, "the triangles around " + feature_name(f) + " do not form one fan");
    }
    std::size_t edge_count = 0;
    for (const auto& r : required_ring_) edge_count += r.size();
    if (edge_count != static_cast<std::size_t>(2 * (3 * k_ - 6)))
      throw InputError(file, "the triangles are not a triangulated sphere over all features");
  }

  /// With --layout: the wedge at a that the prescribed order puts b in (the current edge at a
  /// whose neighbour precedes b among the present neighbours), or kAnyWedge if a has no edge.
  int required_wedge(int a, int b) const {
    if (edges_at_[a].empty()) return kAnyWedge;
    const std::vector<int>& ring = required_ring_[a];
    const auto pos = std::find(ring.begin(), ring.end(), b) - ring.begin();
    const int n = static_cast<int>(ring.size());
    for (int step = 1; step < n; ++step) {
      const int p = ring[(pos - step + n) % n];
      for (int e : edges_at_[a])
        if (edges_[e][0] == p || edges_[e][1] == p) return e;
    }
    return kAnyWedge;
  }
  bool is_required_edge(int a, int b) const {
    const auto& r = required_ring_[a];
    return std::find(r.begin(), r.end(), b) != r.end();
  }

  /// Traces a candidate on both meshes with the given wedges; false when a mesh has no path.
  /// On large meshes both at once (trace_in_parallel_): the same paths, as each mesh's search
  /// only reads the shared layout graph; a target search whose source failed is wasted work.
  bool trace_both(PathCandidate& c, const Room& room = {}) {
    double ls = 0.0, lt = 0.0;
    std::optional<std::vector<int>> ps, pt;
    auto trace_side = [&](std::size_t side) {
      (side == 0 ? ps : pt) = sides_[side].trace(c.from.feature, c.from.edge, c.to.feature,
                                                 c.to.edge, edges_at_, side == 0 ? &ls : &lt, room);
    };
    if (trace_in_parallel_) {
      parallel_for(2, 2, trace_side);
    } else {
      trace_side(0);
      if (ps) trace_side(1);
    }
    if (!ps || !pt) return false;
    c.key = ls / sides_[0].scale() + lt / sides_[1].scale();
    c.source_path = std::move(*ps);
    c.target_path = std::move(*pt);
    c.exact = true;
    return true;
  }

  /// The wedges a traced path uses at its two features on one mesh.
  std::pair<int, int> wedges_used(int side, const PathCandidate& c,
                                  const std::vector<int>& path) const {
    const MeshSide& s = sides_[side];
    return {s.wedge_of(c.from.feature, path[1], edges_at_[c.from.feature]),
            s.wedge_of(c.to.feature, path[path.size() - 2], edges_at_[c.to.feature])};
  }

  // Phase 1: a spanning tree of the features (Kruskal on lazily re-traced path lengths).
  Status build_tree() {
    std::vector<int> component(k_);
    std::iota(component.begin(), component.end(), 0);
    auto find = [&](int x) {
      while (component[x] != x) x = component[x] = component[component[x]];
      return x;
    };
    std::priority_queue<PathCandidate, std::vector<PathCandidate>, std::greater<>> queue;
    for (int a = 0; a < k_; ++a)
      for (int b = a + 1; b < k_; ++b)
        if (options_.required_patches.empty() || is_required_edge(a, b))
          queue.push(candidate(lower_bound(a, b), {a, kAnyWedge}, {b, kAnyWedge}));
    int joined = 0;
    // Seeds first, all of them, cycles included: their vertices are blocked before any other
    // path is traced, so no path crosses them. (A cycle of seeds bounds a region that holds no
    // feature on either mesh, e.g. a virtual cap, so the two meshes still agree.)
    for (const PatchLayoutOptions::SeedPath& seed : options_.seed_paths) {
      accept(seed.a, seed.b, seed.source_path, seed.target_path);
      if (find(seed.a) != find(seed.b)) {
        component[find(seed.a)] = find(seed.b);
        ++joined;
      }
    }
    while (joined < k_ - 1 && !queue.empty()) {
      PathCandidate c = queue.top();
      queue.pop();
      const int a = c.from.feature, b = c.to.feature;
      if (find(a) == find(b)) continue;
      const bool fresh = c.exact && sides_[0].still_free(c.source_path) &&
                         sides_[1].still_free(c.target_path) && consistent_wedges(c);
      if (!fresh) {
        if (!trace_tree_candidate(c)) continue;
        queue.push(std::move(c));
        continue;
      }
      accept(a, b, std::move(c.source_path), std::move(c.target_path));
      component[find(a)] = find(b);
      ++joined;
    }
    if (joined < k_ - 1) {
      std::string lonely;
      for (int f = 0; f < k_; ++f)
        if (edges_at_[f].empty()) lonely += (lonely.empty() ? "" : ", ") + feature_name(f);
      return Failure{message_file(),
                     "the features cannot be joined by consistent non-crossing paths" +
                         (lonely.empty() ? std::string() : " (unreached: " + lonely + ")")};
    }
    return std::nullopt;
  }

  /// Both meshes' paths of a tree candidate leave and enter the features in the same wedges
  /// (and, with --layout, in the prescribed ones).
  bool consistent_wedges(const PathCandidate& c) const {
    const auto ws = wedges_used(0, c, c.source_path);
    const auto wt = wedges_used(1, c, c.target_path);
    if (ws != wt || ws.first == kOnPath || ws.second == kOnPath) return false;
    if (options_.required_patches.empty()) return true;
    const int ra = required_wedge(c.from.feature, c.to.feature);
    const int rb = required_wedge(c.to.feature, c.from.feature);
    return (ra == kAnyWedge || ra == ws.first) && (rb == kAnyWedge || rb == ws.second);
  }

  /// Tree paths keep a free vertex on both sides at both features where the meshes allow: the
  /// single face of a tree will be split from every corner.
  bool trace_keeping_room(PathCandidate& c) {
    return trace_both(c, Room{true, true, true, true}) || trace_both(c);
  }

  bool trace_tree_candidate(PathCandidate& c) {
    const int a = c.from.feature, b = c.to.feature;
    if (!options_.required_patches.empty()) {
      PathCandidate forced = c;
      forced.from.edge = required_wedge(a, b);
      forced.to.edge = required_wedge(b, a);
      if (!trace_keeping_room(forced)) return false;
      forced.from.edge = forced.to.edge = kAnyWedge;
      c = std::move(forced);
      return true;
    }
    PathCandidate free = c;
    free.from.edge = free.to.edge = kAnyWedge;
    if (!trace_keeping_room(free)) return false;
    if (consistent_wedges(free)) {
      c = std::move(free);
      return true;
    }
    // The shortest paths leave a feature on different sides of its paths: force one mesh's
    // wedges on the other and keep the shorter consistent result.
    std::optional<PathCandidate> best;
    for (int side = 0; side < 2; ++side) {
      const auto w = wedges_used(side, free, side == 0 ? free.source_path : free.target_path);
      if (w.first == kOnPath || w.second == kOnPath) continue;
      PathCandidate forced = c;
      forced.from.edge = w.first < 0 ? kAnyWedge : w.first;
      forced.to.edge = w.second < 0 ? kAnyWedge : w.second;
      if (trace_keeping_room(forced) && (!best || forced.key < best->key)) best = std::move(forced);
    }
    if (!best) return false;
    best->from.edge = best->to.edge = kAnyWedge;
    c = std::move(*best);
    return true;
  }

  // Faces of the current layout graph as corner cycles (the graph is connected).
  std::vector<std::vector<Corner>> layout_faces() const {
    std::vector<std::vector<int>> order(k_);
    for (int f = 0; f < k_; ++f) order[f] = sides_[0].sorted_edges(f, edges_at_[f]);
    auto next_ccw = [&](int f, int e) {
      const auto& o = order[f];
      const auto it = std::find(o.begin(), o.end(), e);
      return *(std::next(it) == o.end() ? o.begin() : std::next(it));
    };
    std::set<Corner> seen;
    std::vector<std::vector<Corner>> faces;
    for (int f = 0; f < k_; ++f)
      for (int e : order[f]) {
        Corner start{f, e};
        if (seen.contains(start)) continue;
        std::vector<Corner> face;
        Corner c = start;
        do {
          seen.insert(c);
          face.push_back(c);
          const int leave = next_ccw(c.feature, c.edge);
          const int other = edges_[leave][0] == c.feature ? edges_[leave][1] : edges_[leave][0];
          c = {other, leave};
        } while (!(c == start) && face.size() <= edges_.size() * 2);
        faces.push_back(std::move(face));
      }
    return faces;
  }

  // Phase 2: split every face by its shortest realizable diagonal until all are triangles.
  Status fill_faces() {
    int attempt = 0;
    for (int round = 0;; ++round) {
      const std::vector<std::vector<Corner>> stuck = try_fill();
      if (stuck.empty()) return std::nullopt;
      if (round >= options_.max_steiner_rounds)
        return Failure{message_file(), "no consistent patch layout: the paths around " +
                                           feature_name(stuck.front().front().feature) +
                                           " cannot be completed to triangles"};
      // A wide round that finds nothing to split for the wanted diagonals would repeat itself
      // (the meshes did not change): the next round refines for the next shortest diagonals.
      if (refine_faces(stuck, round >= 4, attempt) == 0 && round >= 4) ++attempt;
    }
  }

  /// Splits faces while possible; returns the faces that remained larger than a triangle (empty
  /// when the layout is complete).
  std::vector<std::vector<Corner>> try_fill() {
    std::priority_queue<PathCandidate, std::vector<PathCandidate>, std::greater<>> queue;
    std::set<std::pair<Corner, Corner>> pushed;
    std::map<Corner, int> face_of;
    std::vector<std::vector<Corner>> faces;
    auto refresh = [&] {
      faces = layout_faces();
      face_of.clear();
      for (int i = 0; i < static_cast<int>(faces.size()); ++i)
        for (const Corner& c : faces[i]) face_of[c] = i;
      for (const auto& face : faces) {
        const int n = static_cast<int>(face.size());
        if (n <= 3) continue;
        for (int i = 0; i < n; ++i)
          for (int j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;  // neighbours along the face
            const Corner &ci = face[i], &cj = face[j];
            if (!allowed_diagonal(ci, cj)) continue;
            if (!pushed.insert({ci, cj}).second) continue;
            queue.push(candidate(lower_bound(ci.feature, cj.feature), ci, cj));
          }
      }
    };
    refresh();
    while (!queue.empty()) {
      PathCandidate c = queue.top();
      queue.pop();
      const auto fi = face_of.find(c.from), fj = face_of.find(c.to);
      if (fi == face_of.end() || fj == face_of.end() || fi->second != fj->second ||
          adjacent(c.from.feature, c.to.feature))
        continue;
      const std::pair<int, int> corners{c.from.edge, c.to.edge};
      // A path traced before a neighbouring diagonal split its wedge may now leave from the
      // other part of it: only a path in exactly the candidate's wedges on both meshes is used.
      if (!c.exact || !sides_[0].still_free(c.source_path) ||
          !sides_[1].still_free(c.target_path) || wedges_used(0, c, c.source_path) != corners ||
          wedges_used(1, c, c.target_path) != corners) {
        // The diagonal splits its face into two; a side that will still need diagonals of its
        // own keeps a free vertex at both features if the meshes allow it.
        const auto& face = faces[fi->second];
        const int n = static_cast<int>(face.size());
        const int i = static_cast<int>(std::find(face.begin(), face.end(), c.from) - face.begin());
        const int j = static_cast<int>(std::find(face.begin(), face.end(), c.to) - face.begin());
        const int d = (j - i + n) % n;
        const bool first_child_open = n - d + 1 > 3, second_child_open = d + 1 > 3;
        const Room room{first_child_open, second_child_open, second_child_open, first_child_open};
        if (trace_both(c, room) || trace_both(c)) queue.push(std::move(c));
        continue;
      }
      accept(c.from.feature, c.to.feature, std::move(c.source_path), std::move(c.target_path));
      refresh();
    }
    std::vector<std::vector<Corner>> stuck;
    for (const auto& face : faces)
      if (face.size() != 3 || face[0].feature == face[1].feature ||
          face[1].feature == face[2].feature || face[0].feature == face[2].feature)
        stuck.push_back(face);
    return stuck;
  }

  /// Steiner refinement of faces no diagonal could split, as little as possible: a corner whose
  /// wedge has no free vertex (paths leave the feature through neighbouring ring vertices)
  /// gets one by splitting the first ring edge inside the wedge; a mesh whose corners all have
  /// room but whose face is still stuck (paths too close together) has every edge that joins
  /// two path vertices inside the face split.
  /// Returns the number of edges split (on both meshes).
  int refine_faces(const std::vector<std::vector<Corner>>& stuck, bool wide, int attempt) {
    // Per stuck face, the one diagonal to make room for: the shortest allowed one (by the
    // straight-line bound). Only its two corners are refined, so every round adds a handful
    // of vertices instead of refining every corner of the face.
    // After a round that could not refine anything for it, the next shortest one.
    std::vector<std::array<Corner, 2>> wanted;
    for (const auto& face : stuck) {
      std::vector<std::pair<double, std::array<Corner, 2>>> options;
      const int n = static_cast<int>(face.size());
      for (int i = 0; i < n; ++i)
        for (int j = i + 2; j < n; ++j) {
          if (i == 0 && j == n - 1) continue;
          if (!allowed_diagonal(face[i], face[j])) continue;
          options.push_back({lower_bound(face[i].feature, face[j].feature), {face[i], face[j]}});
        }
      // Stable: among equal bounds the first in face order, as a strict "<" scan picks it.
      std::stable_sort(options.begin(), options.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      wanted.push_back(options.empty() ? std::array<Corner, 2>{face.front(), face.front()}
                                       : options[attempt % options.size()].second);
    }
    int split_count = 0;
    for (MeshSide& side : sides_) {
      std::vector<std::array<int, 2>> splits;
      std::unordered_set<std::uint64_t> chosen;
      auto add = [&](int p, int q) {
        if (!side.is_path_edge(p, q) && chosen.insert(undirected_edge_key(p, q)).second)
          splits.push_back({p, q});
      };
      for (std::size_t k = 0; k < stuck.size(); ++k) {
        bool any_empty = false;
        for (const Corner& c : wanted[k]) {
          const int a = side.feature_vertex(c.feature);
          const std::span<const int> ring = side.ring_of(a);
          const int n = static_cast<int>(ring.size());
          const int start = side.first_step_position(c.feature, c.edge);
          bool has_free = false;
          for (int i = 1; i < n; ++i) {
            const int u = ring[(start + i) % n];
            if (side.wedge_of(c.feature, u, edges_at_[c.feature]) != c.edge) break;
            has_free |= !side.is_blocked(u);
          }
          if (has_free) continue;
          any_empty = true;
          // The wedge's first ring edge lies on a path when the path that bounds the wedge
          // runs back along the ring (it left through a ring vertex and passes the next one):
          // then the spoke to that next vertex is split instead, which puts a free vertex
          // next to the feature inside the wedge all the same.
          const int next = ring[(start + 1) % n];
          if (side.is_path_edge(ring[start], next))
            add(a, next);
          else
            add(ring[start], next);
        }
        if (any_empty) continue;
        // Both corners have room on this mesh; if the diagonal still cannot be traced here, the
        // paths around the face pinch it shut somewhere between the two corners. Split the
        // chords (edges joining two path vertices) on the frontier of what each corner can
        // reach: the two reachable regions grow towards each other, a few vertices per round.
        const Corner &ca = wanted[k][0], &cb = wanted[k][1];
        if (side.trace(ca.feature, ca.edge, cb.feature, cb.edge, edges_at_, nullptr)) continue;
        if (!wide) {
          for (const Corner& c : {ca, cb}) {
            const std::vector<char> reach =
                side.reachable_from(c.feature, c.edge, edges_at_[c.feature]);
            for (const auto& [p, q] : side.chords_facing(reach)) add(p, q);
          }
          continue;
        }
        // Still shut after a few rounds: every chord inside the face.
        std::vector<int> label(side.mesh().num_faces(), -1);
        const int seed = side.find_face(side.wedge_face(ca.feature, ca.edge));
        if (seed < 0) continue;
        for (int f : side.region_faces(seed, label, 0)) {
          const Face& tri = side.mesh().faces[f];
          for (int i = 0; i < 3; ++i)
            if (side.is_blocked(tri[i]) && side.is_blocked(tri[(i + 1) % 3]))
              add(tri[i], tri[(i + 1) % 3]);
        }
      }
      split_count += static_cast<int>(splits.size());
      side.split_edges(splits);
    }
    return split_count;
  }

  /// A diagonal the layout may gain between two corners of one face: distinct features not
  /// joined yet (and, with --layout, a prescribed edge in its prescribed wedges).
  bool allowed_diagonal(const Corner& ci, const Corner& cj) const {
    if (ci.feature == cj.feature || adjacent(ci.feature, cj.feature)) return false;
    if (options_.required_patches.empty()) return true;
    return is_required_edge(ci.feature, cj.feature) &&
           required_wedge(ci.feature, cj.feature) == ci.edge &&
           required_wedge(cj.feature, ci.feature) == cj.edge;
  }

  /// Patch ids per mesh face; splits interior edges that join two vertices of one patch side
  /// (they would be dividing edges of the straight-sided domain) and labels again.
  Outcome<PatchLayout> finish() {
    PatchLayout out;
    out.features = features_;
    out.edges = edges_;
    const std::vector<std::vector<Corner>> faces = layout_faces();
    for (const auto& face : faces) {
      // The face walk runs clockwise around the face; patches are counter-clockwise.
      out.patches.push_back({face[0].feature, face[2].feature, face[1].feature});
    }
    for (int side_index = 0; side_index < 2; ++side_index) {
      MeshSide& side = sides_[side_index];
      std::vector<int> label;
      for (int round = 0;; ++round) {
        label.assign(side.mesh().num_faces(), -1);
        for (int p = 0; p < static_cast<int>(faces.size()); ++p) {
          const int seed = side.find_face(side.wedge_face(faces[p][0].feature, faces[p][0].edge));
          if (seed < 0) throw InternalError("patch layout: a wedge face is missing");
          side.region_faces(seed, label, p);
        }
        if (std::find(label.begin(), label.end(), -1) != label.end())
          throw InternalError("patch layout: a mesh face lies in no patch");
        const auto dividing = dividing_edges(side, label, out.patches);
        if (dividing.empty()) break;
        if (round >= options_.max_steiner_rounds)
          return Failure{side.file(),
                         "cannot split the edges that join two vertices of one patch side"};
        side.split_edges(dividing);
      }
      (side_index == 0 ? out.source_face_patch : out.target_face_patch) = std::move(label);
      (side_index == 0 ? out.source_paths : out.target_paths) = side.paths();
      (side_index == 0 ? out.source_steiner_vertices : out.target_steiner_vertices) =
          side.steiner_vertices();
    }
    return out;
  }

  /// Non-path edges inside a patch whose two ends lie on the same side (corners included).
  std::vector<std::array<int, 2>> dividing_edges(
      const MeshSide& side, const std::vector<int>& label,
      const std::vector<std::array<int, 3>>& patches) const {
    // Which layout edges each boundary vertex lies on (a feature: all of its edges).
    std::unordered_map<int, std::vector<int>> on_edges;
    for (int e = 0; e < static_cast<int>(side.paths().size()); ++e)
      for (int v : side.paths()[e]) on_edges[v].push_back(e);
    std::vector<std::array<int, 2>> out;
    std::unordered_set<std::uint64_t> seen;
    const auto& faces = side.mesh().faces;
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
      const auto& patch = patches[label[f]];
      for (int i = 0; i < 3; ++i) {
        const int p = faces[f][i], q = faces[f][(i + 1) % 3];
        if (side.is_path_edge(p, q)) continue;
        const auto ip = on_edges.find(p), iq = on_edges.find(q);
        if (ip == on_edges.end() || iq == on_edges.end()) continue;
        for (int e : ip->second) {
          const bool in_patch = std::count(patch.begin(), patch.end(), edges_[e][0]) &&
                                std::count(patch.begin(), patch.end(), edges_[e][1]);
          if (in_patch && std::count(iq->second.begin(), iq->second.end(), e) &&
              seen.insert(undirected_edge_key(p, q)).second) {
            out.push_back({p, q});
            break;
          }
        }
      }
    }
    return out;
  }

  PatchLayoutOptions options_;
  std::vector<VertexPair> features_;
  int k_;
  std::array<MeshSide, 2> sides_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::vector<int>> edges_at_;
  bool trace_in_parallel_;  ///< see trace_both
  std::vector<std::vector<int>> required_ring_;
};

}  // namespace

Outcome<PatchLayout> try_patch_layout(const PatchLayoutInput& source,
                                      const PatchLayoutInput& target,
                                      const std::vector<VertexPair>& features,
                                      const PatchLayoutOptions& options) {
  if (features.size() < 4)
    return Failure{options.pairs_file,
                   std::to_string(features.size()) +
                       " pairs; a closed mesh needs at least 4 corresponding features"};
  return LayoutBuilder(source, target, features, options).run();
}

PatchLayout build_patch_layout(const PatchLayoutInput& source, const PatchLayoutInput& target,
                               const std::vector<VertexPair>& features,
                               const PatchLayoutOptions& options) {
  return try_patch_layout(source, target, features, options).take();
}

}  // namespace metamorph
