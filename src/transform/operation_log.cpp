#include "transform/operation_log.h"

#include <algorithm>

#include "core/errors.h"
#include "transform/triangulation.h"

namespace metamorph {

void OperationLog::append(double time, OperationKind kind, int vertex, std::span<const int> removed,
                          std::span<const Face> added) {
  if (!entries_.empty() && time < entries_.back().time)
    throw InternalError("operation log stamps must not decrease");
  entries_.push_back({time, kind, vertex, static_cast<std::uint32_t>(removed_.size()),
                      static_cast<std::uint32_t>(added_.size())});
  removed_.insert(removed_.end(), removed.begin(), removed.end());
  added_.insert(added_.end(), added.begin(), added.end());
}

std::span<const int> OperationLog::removed(std::size_t i) const {
  const std::size_t end = i + 1 < entries_.size() ? entries_[i + 1].removed_begin : removed_.size();
  return {removed_.data() + entries_[i].removed_begin, end - entries_[i].removed_begin};
}

std::span<const Face> OperationLog::added(std::size_t i) const {
  const std::size_t end = i + 1 < entries_.size() ? entries_[i + 1].added_begin : added_.size();
  return {added_.data() + entries_[i].added_begin, end - entries_[i].added_begin};
}

std::size_t OperationLog::count(OperationKind kind) const {
  return static_cast<std::size_t>(std::count_if(entries_.begin(), entries_.end(),
                                                [kind](const Entry& e) { return e.kind == kind; }));
}

void OperationLog::apply(std::size_t i, Triangulation& triangulation) const {
  triangulation.replace(removed(i), added(i));
}

std::size_t OperationLog::end_of_time(double t) const {
  return static_cast<std::size_t>(
      std::upper_bound(entries_.begin(), entries_.end(), t,
                       [](double value, const Entry& e) { return value < e.time; }) -
      entries_.begin());
}

}  // namespace metamorph
