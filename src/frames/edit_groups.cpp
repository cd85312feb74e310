#include "frames/edit_groups.h"

#include <algorithm>
#include <map>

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
  const int local = static_cast<int>(ops_.size());
  parent_.push_back(local);
  ops_.emplace_back();
  ops_.back().time = time;
  ops_.back().swap = log.entry(i).kind != OperationKind::vro &&
                     log.entry(i).kind != OperationKind::vso && log.removed(i).size() == 2 &&
                     log.added(i).size() == 2;
  for (int tri : log.removed(i)) {
    ops_.back().removed_faces.push_back(replay_.triangle(tri).v);
    const auto [op, k] = made_[tri];
    if (op >= 0) {
      parent_[root(local)] = root(op);  // made at this stamp: one group
      ops_[static_cast<std::size_t>(op)].kept[static_cast<std::size_t>(k)] = 0;
      made_[tri] = {-1, -1};
    } else {
      Op& o = ops_.back();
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
  Op& o = ops_.back();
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
  // One group per root, ordered by the root's op index.
  std::map<int, EditGroup> groups;
  std::map<int, bool> swaps_only;
  for (int i = 0; i < static_cast<int>(ops_.size()); ++i) swaps_only[root(i)] = true;
  for (int i = 0; i < static_cast<int>(ops_.size()); ++i) {
    EditGroup& g = groups[root(i)];
    Op& o = ops_[static_cast<std::size_t>(i)];
    g.time = o.time;
    g.old_ids.insert(g.old_ids.end(), o.old_ids.begin(), o.old_ids.end());
    g.old_faces.insert(g.old_faces.end(), o.old_faces.begin(), o.old_faces.end());
    g.created = std::max(g.created, o.old_created);
    for (std::size_t k = 0; k < o.new_ids.size(); ++k) {
      if (o.kept[k]) g.new_faces.push_back(o.new_faces[k]);
      made_[o.new_ids[k]] = {-1, -1};
    }
    swaps_only[root(i)] &= o.swap;
    g.swaps.push_back({std::move(o.removed_faces), std::move(o.new_faces)});
  }
  std::vector<EditGroup> out;
  out.reserve(groups.size());
  for (auto& [r, g] : groups) {
    if (!swaps_only[r]) g.swaps.clear();
    out.push_back(std::move(g));
  }
  ops_.clear();
  parent_.clear();
  return out;
}

}  // namespace metamorph
