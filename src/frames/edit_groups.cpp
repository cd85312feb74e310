#include "frames/edit_groups.h"

#include <algorithm>

namespace metamorph {

EditGrouper::EditGrouper(const MorphProblem& problem, const std::vector<Point2>& domain)
    : replay_(domain, problem.source_faces),
      created_(static_cast<std::size_t>(replay_.triangle_capacity()), -1.0),
      made_(created_.size(), {-1, -1}) {}

int EditGrouper::root(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
  return i;
}

void EditGrouper::add(const OperationLog& log, std::size_t i) {
  const double time = log.entry(i).time;
  const int local = static_cast<int>(used_);
  parent_.push_back(local);
  if (used_ == ops_.size()) ops_.emplace_back();
  Op& o = ops_[used_++];
  o.time = time;
  o.swap = log.entry(i).kind != OperationKind::vro && log.entry(i).kind != OperationKind::vso &&
           log.removed(i).size() == 2 && log.added(i).size() == 2;
  o.removed_faces.clear();
  o.old_ids.clear();
  o.old_faces.clear();
  o.old_created = -1.0;
  o.new_ids.clear();
  o.new_faces.clear();
  o.kept.clear();
  for (int tri : log.removed(i)) {
    o.removed_faces.push_back(replay_.triangle(tri).v);
    const auto [op, k] = made_[tri];
    if (op >= 0) {
      parent_[root(local)] = root(op);  // made at this stamp: one group
      ops_[static_cast<std::size_t>(op)].kept[static_cast<std::size_t>(k)] = 0;
      made_[tri] = {-1, -1};
    } else {
      o.old_ids.push_back(tri);
      o.old_faces.push_back(replay_.triangle(tri).v);
      o.old_created = std::max(o.old_created, created_[tri]);
    }
  }
  replay_.replace(log.removed(i), log.added(i), &new_ids_);
  const auto capacity = static_cast<std::size_t>(replay_.triangle_capacity());
  if (created_.size() < capacity) {
    created_.resize(capacity, -1.0);
    made_.resize(capacity, {-1, -1});
  }
  const std::span<const Face> added = log.added(i);
  for (std::size_t k = 0; k < new_ids_.size(); ++k) {
    created_[new_ids_[k]] = time;
    made_[new_ids_[k]] = {local, static_cast<int>(o.new_ids.size())};
    o.new_ids.push_back(new_ids_[k]);
    o.new_faces.push_back(added[k]);
    o.kept.push_back(1);
  }
}

std::vector<EditGroup> EditGrouper::close() {
  // One group per root, ordered by the root's op index (a root is an op of the stamp).
  const int n = static_cast<int>(used_);
  slot_.assign(used_, -1);
  int groups = 0;
  for (int r = 0; r < n; ++r)
    if (root(r) == r) slot_[r] = groups++;
  std::vector<EditGroup> out(static_cast<std::size_t>(groups));
  std::vector<char> swaps_only(out.size(), 1);
  for (int i = 0; i < n; ++i) {
    const std::size_t at = static_cast<std::size_t>(slot_[root(i)]);
    EditGroup& g = out[at];
    Op& o = ops_[static_cast<std::size_t>(i)];
    g.time = o.time;
    g.old_ids.insert(g.old_ids.end(), o.old_ids.begin(), o.old_ids.end());
    g.old_faces.insert(g.old_faces.end(), o.old_faces.begin(), o.old_faces.end());
    g.created = std::max(g.created, o.old_created);
    for (std::size_t k = 0; k < o.new_ids.size(); ++k) {
      if (o.kept[k]) g.new_faces.push_back(o.new_faces[k]);
      made_[o.new_ids[k]] = {-1, -1};
    }
    swaps_only[at] = swaps_only[at] && o.swap;
    g.swaps.push_back({std::move(o.removed_faces), std::move(o.new_faces)});
  }
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!swaps_only[k]) out[k].swaps.clear();
  used_ = 0;
  parent_.clear();
  return out;
}

}  // namespace metamorph
