#pragma once
// The schedule as an operation log (paper section 3.3.2 computed once): every connectivity edit
// of the transformation, in order, each stamped with the time at which it takes effect. An
// entry removes some triangles and adds others (Triangulation::replace), so replaying entries
// with stamp <= t on the source triangulation reproduces the connectivity K(t) exactly.

#include <cstdint>
#include <span>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

class Triangulation;

enum class OperationKind : std::uint8_t {
  vro,             ///< vertex removal: star replaced by a triangulated hole
  vso,             ///< vertex split: 1:3 in a face, 2:4 on an edge, 1:2 on a boundary edge
  eso_refine,      ///< swap improving 3D aspect ratio after a VSO or an edge insertion
  eso_vro,         ///< swap reducing 3D distortion after a VRO
  eso_first_pass,  ///< swap inserting a target edge (FirstPassEdgeSwap)
};

class OperationLog {
 public:
  struct Entry {
    double time;
    OperationKind kind;
    int vertex;  ///< the vertex removed or inserted (-1 for swaps)
    std::uint32_t removed_begin;
    std::uint32_t added_begin;
  };

  void append(double time, OperationKind kind, int vertex, std::span<const int> removed,
              std::span<const Face> added);

  std::size_t size() const { return entries_.size(); }
  const Entry& entry(std::size_t i) const { return entries_[i]; }
  std::span<const int> removed(std::size_t i) const;
  std::span<const Face> added(std::size_t i) const;
  std::size_t count(OperationKind kind) const;

  /// Applies entry i to a triangulation that has replayed entries 0..i-1.
  void apply(std::size_t i, Triangulation& triangulation) const;
  /// Index of the first entry with time > t (entries are in non-decreasing time order).
  std::size_t end_of_time(double t) const;

 private:
  std::vector<Entry> entries_;
  std::vector<int> removed_;
  std::vector<Face> added_;
};

}  // namespace metamorph
