#pragma once
// The operation log cut into edit groups, the unit an overlay glide smooths (issue 18 part 3):
// the operations of one stamp that edit connected triangles happen at the same instant, so a
// frame never shows the state between them; one glide has to carry them all. Within a stamp an
// operation that removes a triangle another operation of the stamp made joins that operation's
// group (union-find over the stamp's operations, replaying the log on the domain).

#include <array>
#include <cstddef>
#include <vector>

#include "transform/morph_problem.h"
#include "transform/operation_log.h"
#include "transform/triangulation.h"

namespace metamorph {

/// One group of connected edits at one stamp: the triangles it replaces and those it leaves.
struct EditGroup {
  double time = 0.0;
  std::vector<int> old_ids;  ///< triangles created before the stamp that the group removes
  std::vector<Face> old_faces;
  std::vector<Face> new_faces;  ///< triangles the group adds and keeps
  double created = -1.0;        ///< latest creation stamp of an old triangle (-1: the source's)
  /// Its operations in log order when all are swaps (each: the faces it removes, then the
  /// faces it adds), else empty: the steps GlideBuilder::build_steps glides one at a time.
  std::vector<std::array<std::vector<Face>, 2>> swaps;
};

/// Replays a log one operation at a time and hands out each stamp's groups.
class EditGrouper {
 public:
  /// \param domain  the morph vertices' domain positions (the replay's points)
  EditGrouper(const MorphProblem& problem, const std::vector<Point2>& domain);

  /// Replays operation i of `log` into the open stamp.
  /// \pre the operations of the open stamp were added in log order, all with i's time
  void add(const OperationLog& log, std::size_t i);

  /// Closes the open stamp: its groups, ordered by their first operation (deterministic).
  std::vector<EditGroup> close();

 private:
  /// One operation of the open stamp.
  struct Op {
    double time = 0.0;
    bool swap = false;
    std::vector<Face> removed_faces;  ///< every triangle it removes, as it was
    std::vector<int> old_ids;
    std::vector<Face> old_faces;
    double old_created = -1.0;
    std::vector<int> new_ids;
    std::vector<Face> new_faces;
    std::vector<char> kept;
  };
  int root(int i);

  Triangulation replay_;
  std::vector<double> created_;  ///< per triangle id its creation stamp (-1: the source's)
  /// Per triangle id made in the open stamp: the op (index in the stamp) and entry.
  std::vector<std::array<int, 2>> made_;
  /// ops_[0, used_) are the open stamp's; the slots beyond keep their buffers for the next
  /// stamps (a 500k morph has ~1M stamps: fresh vectors per operation were ~9 % of the
  /// geomorph stage in malloc and free).
  std::vector<Op> ops_;
  std::size_t used_ = 0;
  std::vector<int> parent_;  ///< union-find over ops_[0, used_)
  std::vector<int> new_ids_;
  std::vector<int> slot_;  ///< close(): per root op, its group's index in the result
};

}  // namespace metamorph
