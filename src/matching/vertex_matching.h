#pragma once
// VertexMatching() of the paper (section 3.3.2): a source vertex and a target vertex are matched
// when they are each other's nearest neighbour in the domain and moving the source vertex onto
// the target vertex keeps the source embedding fold-over free (exact predicates). One-to-one;
// boundary vertices only along the same side; corners are always matched. The moved ("snapped")
// source embedding becomes the reference map from the domain to the source surface.

#include <array>
#include <vector>

#include "core/predicates.h"
#include "embedding/boundary_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct EmbeddedMesh {
  const TriangleMesh* mesh = nullptr;
  const BoundaryLayout* layout = nullptr;
  std::vector<Point2> domain;  ///< embedding
};

struct VertexMatching {
  std::vector<int> source_to_target;   ///< -1 when unmatched
  std::vector<int> target_to_source;   ///< -1 when unmatched
  std::vector<Point2> snapped_source;  ///< source embedding with matched vertices moved
  int matched = 0;
};

struct MatchingOptions {
  /// Match boundary vertices along their side. Off for the patches of a closed mesh: a side
  /// vertex belongs to two patches, and a match made in one could fold the other.
  bool match_sides = true;
  /// Pairs (source, target) matched before any other, like the corners: features aligned inside
  /// the patch (section 3.2). \pre each pair is at the same domain point, interior.
  std::vector<std::array<int, 2>> forced;
};

/// \pre both embeddings fold-over free, corners in corresponding order
VertexMatching match_vertices(const EmbeddedMesh& source, const EmbeddedMesh& target,
                              const MatchingOptions& options = {});

}  // namespace metamorph
