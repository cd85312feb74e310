#pragma once
// The one shortest-path search along mesh edges: Dijkstra, or A* when the caller gives a lower
// bound of the distance left. The patch layout's path tracing (A* in layout/layout_side.cpp),
// the patch split's cheapest paths (layout/patch_split.cpp), the edge-path distances
// (layout/mesh_paths.cpp), the genus disks' distances (layout/genus_layout.cpp) and the
// system of loops' shortest forest (layout/system_of_loops.cpp) differ only in what a step
// costs, which vertices may be entered and when the search stops: they pass those in as
// functions, inlined here (a template, as the searches run in the layouts' inner loops).
//
// The order of work is fixed (one binary heap of (key, vertex), ties to the smaller vertex),
// so a search gives the same path on every run and every machine.

#include <functional>
#include <limits>
#include <queue>
#include <type_traits>
#include <utility>
#include <vector>

namespace metamorph {

class EdgePathSearch {
 public:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity();

  /// A search over vertices 0 .. vertex_count - 1, none reached.
  explicit EdgePathSearch(int vertex_count = 0)
      : distance_(vertex_count, kUnreached), previous_(vertex_count, -1) {}
  /// A search that only lowers `distances` (a vertex already nearer is not entered); the
  /// touched list does not cover them.
  explicit EdgePathSearch(std::vector<double> distances)
      : distance_(std::move(distances)), previous_(distance_.size(), -1) {}

  /// Every vertex unreached again, in time proportional to the vertices the last search reached.
  void reset() {
    for (int v : touched_) distance_[v] = kUnreached, previous_[v] = -1;
    touched_.clear();
    queue_ = {};
  }

  /// A start vertex at distance `d`, queued with key `d + bound`.
  void start(int v, double d = 0.0, double bound = 0.0) {
    enter(v, d, -1);
    queue_.push({d + bound, v});
  }

  /// Relaxes the edges from `v` at distance `d`: `through(v, u, d)` is u's distance by v
  /// (kUnreached: u may not be entered from v; `through(v, u, d, i)` when it takes u's index i
  /// in neighbours(v)), `bound(u)` a lower bound of what is left from
  /// u (0 for Dijkstra), `entered(u, v)` is told of every improvement.
  template <class Neighbours, class Through, class Bound, class Entered>
  void expand(int v, double d, const Neighbours& neighbours, const Through& through,
              const Bound& bound, const Entered& entered) {
    int i = 0;  // u's place among v's neighbours, for a `through` that looks steps up by it
    for (int u : neighbours(v)) {
      double du;
      if constexpr (std::is_invocable_v<const Through&, int, int, double, int>)
        du = through(v, u, d, i++);
      else
        du = through(v, u, d);
      if (!(du < distance_[u])) continue;
      enter(u, du, v);
      entered(u, v);
      queue_.push({du + bound(u), u});
    }
  }
  template <class Neighbours, class Through, class Bound>
  void expand(int v, double d, const Neighbours& neighbours, const Through& through,
              const Bound& bound) {
    expand(v, d, neighbours, through, bound, [](int, int) {});
  }

  /// Pops vertices in key order until `stop(key, v)` says so (returns that v) or the queue is
  /// empty (returns -1), expanding each vertex popped at its current distance.
  template <class Neighbours, class Through, class Bound, class Stop, class Entered>
  int run(const Neighbours& neighbours, const Through& through, const Bound& bound,
          const Stop& stop, const Entered& entered) {
    while (!queue_.empty()) {
      const auto [key, v] = queue_.top();
      queue_.pop();
      if (stop(key, v)) return v;
      const double d = distance_[v];
      if (key > d + bound(v)) continue;  // a stale entry: v was reached shorter since
      expand(v, d, neighbours, through, bound, entered);
    }
    return -1;
  }
  template <class Neighbours, class Through, class Bound, class Stop>
  int run(const Neighbours& neighbours, const Through& through, const Bound& bound,
          const Stop& stop) {
    return run(neighbours, through, bound, stop, [](int, int) {});
  }

  double distance(int v) const { return distance_[v]; }
  /// The vertex v was reached from (-1 for a start or an unreached vertex).
  int previous(int v) const { return previous_[v]; }
  /// The start, ..., v by the predecessors.
  std::vector<int> path_to(int v) const {
    std::vector<int> path;
    for (; v >= 0; v = previous_[v]) path.push_back(v);
    return {path.rbegin(), path.rend()};
  }
  std::vector<double>& distances() { return distance_; }

 private:
  void enter(int v, double d, int from) {
    if (distance_[v] == kUnreached) touched_.push_back(v);
    distance_[v] = d;
    previous_[v] = from;
  }

  using Item = std::pair<double, int>;  // (key, vertex)
  std::vector<double> distance_;
  std::vector<int> previous_;
  std::vector<int> touched_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue_;
};

/// Dijkstra: no lower bound; a search that runs until the queue is empty.
inline constexpr auto kNoBound = [](int) { return 0.0; };
inline constexpr auto kNeverStop = [](double, int) { return false; };

}  // namespace metamorph
