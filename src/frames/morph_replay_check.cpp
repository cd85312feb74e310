#include "frames/morph_replay_check.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/errors.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

// Every edit metamorph makes replaces a disk by a disk with the same boundary; a file could name
// any triangles, and a region pinched at a vertex would leave that vertex without its triangle.
// The regions are small: sorted vectors of directed edges packed into one integer each (a sort
// and a search compare one word), reused from edit to edit (`DiskScratch`), and the vertices
// counted by marks instead of sorted; a map per edit was a third of `extract`, these vectors of
// pairs and a sort of the vertices were still 28 % of it (docs/benchmarks.md).
using EdgeKey = std::uint64_t;

/// Vertex ids are checked to be non-negative when read: the key order is (a, b)'s order.
EdgeKey edge_key(int a, int b) {
  return (static_cast<EdgeKey>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}
int edge_from(EdgeKey e) { return static_cast<int>(e >> 32); }
int edge_to(EdgeKey e) { return static_cast<int>(e & 0xffffffffu); }

/// Sorts the few edges of one edit (3 to ~30): insertion sort, without std::sort's set-up.
void sort_small(std::vector<EdgeKey>& keys) {
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const EdgeKey k = keys[i];
    std::size_t j = i;
    for (; j > 0 && keys[j - 1] > k; --j) keys[j] = keys[j - 1];
    keys[j] = k;
  }
}

struct DiskScratch {
  std::vector<EdgeKey> directed, boundary;
  std::vector<std::uint32_t> mark;  ///< per vertex: the last epoch that counted it
  std::uint32_t epoch = 0;
};

/// The number of distinct vertices of `faces`.
/// \pre scratch.mark has a slot for every vertex (ids are checked against the patch's when read)
std::size_t vertex_count(std::span<const Face> faces, DiskScratch& scratch) {
  if (++scratch.epoch == 0) {  // (after 2^32 counts: start the epochs over)
    std::fill(scratch.mark.begin(), scratch.mark.end(), 0u);
    scratch.epoch = 1;
  }
  std::size_t count = 0;
  for (const Face& f : faces)
    for (const int v : f) {
      if (scratch.mark[v] != scratch.epoch) {
        scratch.mark[v] = scratch.epoch;
        ++count;
      }
    }
  return count;
}

/// The checks shared by both kinds of region: `boundary` (sorted directed edges) is one simple
/// loop and V - E + F = 1 (a topological disk), with V = `vertices`.
/// \throw InternalError describing the problem.
void check_disk(const DiskScratch& scratch, std::size_t vertices, std::size_t interior_halves,
                std::size_t faces, const char* what) {
  const std::vector<EdgeKey>& boundary = scratch.boundary;
  const long long edges = static_cast<long long>(boundary.size() + interior_halves / 2);
  for (std::size_t e = 1; e < boundary.size(); ++e)
    if (edge_from(boundary[e]) == edge_from(boundary[e - 1]))
      throw InternalError(std::string(what) + " is pinched at vertex " +
                          std::to_string(edge_from(boundary[e])));
  if (static_cast<long long>(vertices) - edges + static_cast<long long>(faces) != 1 ||
      boundary.empty())
    throw InternalError(std::string(what) + " is not a disk");
  std::size_t loop = 0;
  const int first = edge_from(boundary.front());
  for (int v = first;;) {  // one loop through every boundary edge
    const auto step = std::lower_bound(boundary.begin(), boundary.end(), edge_key(v, 0));
    if (step == boundary.end() || edge_from(*step) != v)
      throw InternalError(std::string(what) + " has an open boundary");
    v = edge_to(*step);
    ++loop;
    if (v == first || loop > boundary.size()) break;
  }
  if (loop != boundary.size())
    throw InternalError(std::string(what) + " has more than one boundary loop");
}

/// The boundary of a set of faces (any triangles a file names) as sorted directed edges, after
/// checking that they form a topological disk.
const std::vector<EdgeKey>& disk_boundary(std::span<const Face> faces, const char* what,
                                          DiskScratch& scratch) {
  std::vector<EdgeKey>&directed = scratch.directed, &boundary = scratch.boundary;
  directed.clear();
  boundary.clear();
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) directed.push_back(edge_key(f[k], f[(k + 1) % 3]));
  sort_small(directed);
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end())
    throw InternalError(std::string(what) + " uses an edge twice in one direction");
  const std::size_t vertices = vertex_count(faces, scratch);
  std::size_t interior_halves = 0;
  for (const EdgeKey e : directed) {
    if (std::binary_search(directed.begin(), directed.end(), edge_key(edge_to(e), edge_from(e))))
      ++interior_halves;
    else
      boundary.push_back(e);  // sorted, as `directed` is
  }
  check_disk(scratch, vertices, interior_halves, faces.size(), what);
  return boundary;
}

/// The same for triangles of a consistent triangulation, whose adjacency gives the interior
/// edges directly: an edge is on the region's boundary where its neighbour is outside it (or
/// none). `shared` gets the boundary edges that have a neighbour.
void region_boundary(const Triangulation& replay, std::span<const int> region,
                     std::span<const Face> faces, DiskScratch& scratch,
                     std::vector<EdgeKey>& shared) {
  std::vector<EdgeKey>& boundary = scratch.boundary;
  boundary.clear();
  shared.clear();
  std::size_t interior_halves = 0;
  for (const int t : region) {
    const auto& tri = replay.triangle(t);
    for (int k = 0; k < 3; ++k) {
      const EdgeKey edge = edge_key(tri.v[(k + 1) % 3], tri.v[(k + 2) % 3]);
      if (tri.n[k] >= 0 && std::find(region.begin(), region.end(), tri.n[k]) != region.end()) {
        ++interior_halves;
        continue;
      }
      boundary.push_back(edge);
      if (tri.n[k] >= 0) shared.push_back(edge);
    }
  }
  // One triangle, or two neighbours, of the consistent triangulation (check_local: strictly
  // counter-clockwise, so three distinct corners, and two triangles share at most one edge) is a
  // disk by construction: most edits (a VSO in a face, every swap) need no check here.
  if (region.size() == 1 || (region.size() == 2 && interior_halves == 2)) return;
  sort_small(boundary);
  check_disk(scratch, vertex_count(faces, scratch), interior_halves, faces.size(),
             "the region an edit removes");
}

/// The checks, edit by edit, of the replay that builds the glides.
class CheckedReplay final : public ReplayWatcher {
 public:
  explicit CheckedReplay(const PatchMorph& patch)
      : p_(patch.problem), log_(patch.transformation.log) {
    scratch_.mark.assign(p_.vertices.size(), 0u);
  }

  /// The edit being checked (0 also for the start connectivity), for the message.
  std::size_t edit() const { return i_; }

  void started(const Triangulation& replay) override {
    replay.check_consistency();
    // The ends: only source vertices at t = 0, only target vertices at t = 1.
    check_present(replay, "t = 0", [](const MorphVertex& mv) { return mv.source_index >= 0; });
  }

  void before_edit(std::size_t i, const Triangulation& replay) override {
    i_ = i;
    const OperationLog::Entry& e = log_.entry(i);
    vertex_op_ = e.kind == OperationKind::vso || e.kind == OperationKind::vro;
    if (vertex_op_ &&
        (e.vertex < 0 || replay.has_vertex(e.vertex) != (e.kind == OperationKind::vro)))
      throw InternalError(e.kind == OperationKind::vso ? "a VSO of a present vertex"
                                                       : "a VRO of an absent vertex");
    // Both sides of the edit are disks, and every edge the removed region shares with a
    // triangle that stays is an edge of the added boundary (only edges on the domain
    // boundary may change: a VRO of a boundary vertex, a VSO on a boundary edge).
    const auto old_tris = log_.removed(i);
    removed_.clear();
    for (const int t : old_tris) {
      if (t < 0 || t >= replay.triangle_capacity() || !replay.is_alive(t))
        throw InternalError("an edit of a dead or unknown triangle");
      removed_.push_back(replay.triangle(t).v);
    }
    if (removed_.empty()) throw InternalError("an edit that removes no triangle");
    region_boundary(replay, old_tris, removed_, scratch_, shared_);
    const auto& added = disk_boundary(log_.added(i), "the triangles an edit adds", scratch_);
    for (const auto& edge : shared_)
      if (!std::binary_search(added.begin(), added.end(), edge))
        throw InternalError("the triangles an edit adds do not fit the region it removes");
  }

  void after_edit(std::size_t i, const Triangulation& replay, std::span<const int> added) override {
    replay.check_local(added);
    const OperationLog::Entry& e = log_.entry(i);
    if (vertex_op_ && replay.has_vertex(e.vertex) != (e.kind == OperationKind::vso))
      throw InternalError("a vertex operation that does not insert or remove its vertex");
  }

  void finished(const Triangulation& replay) override {
    i_ = log_.size();
    replay.check_consistency();
    check_present(replay, "t = 1", [](const MorphVertex& mv) { return mv.target_index >= 0; });
  }

 private:
  template <class IsEndVertex>
  void check_present(const Triangulation& replay, const char* when, IsEndVertex is_end_vertex) {
    for (int v = 0; v < replay.vertex_capacity(); ++v)
      if (replay.has_vertex(v) && !is_end_vertex(p_.vertices[v]))
        throw InternalError(std::string("vertex ") + std::to_string(v) + " is present at " + when +
                            " but not a vertex of that mesh");
  }

  const MorphProblem& p_;
  const OperationLog& log_;
  std::size_t i_ = 0;
  bool vertex_op_ = false;
  std::vector<Face> removed_;
  std::vector<EdgeKey> shared_;
  DiskScratch scratch_;
};

}  // namespace

Geomorph replay_checked(const fs::path& file, const PatchMorph& patch,
                        const GeomorphOptions& options) {
  CheckedReplay checks(patch);
  try {
    return Geomorph(patch.problem, patch.transformation.log, options, {}, &checks);
  } catch (const InternalError& e) {
    const std::size_t i = checks.edit();
    throw InputError(
        file, "corrupt morph file (" +
                  (i == 0 ? std::string("start connectivity") : "operation " + std::to_string(i)) +
                  " of a patch: " + e.what() + ")");
  } catch (const std::exception& e) {
    throw InputError(file, std::string("corrupt morph file (its operation log does not replay: ") +
                               e.what() + ")");
  }
}

}  // namespace metamorph
