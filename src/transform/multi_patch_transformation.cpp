#include "transform/multi_patch_transformation.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"

namespace metamorph {

TransformationStats SurfaceMorph::stats() const {
  TransformationStats sum;
  for (const PatchMorph& p : patches) {
    const TransformationStats& s = p.transformation.stats;
    sum.vro += s.vro;
    sum.vso += s.vso;
    sum.forced_vro += s.forced_vro;
    sum.eso_vro += s.eso_vro;
    sum.eso_refine += s.eso_refine;
    sum.eso_first_pass += s.eso_first_pass;
    sum.postponed_edges += s.postponed_edges;
    sum.deferred_vro += s.deferred_vro;
    sum.matched_edges += s.matched_edges;
  }
  if (patches.size() > 1) {
    // A side vertex is removed or inserted in both of its patches: count it once.
    sum.vro = sum.vso = 0;
    for (const MorphVertex& v : vertices) {
      sum.vro += v.source_index >= 0 && v.target_index < 0;
      sum.vso += v.source_index < 0;
    }
  }
  return sum;
}

std::size_t SurfaceMorph::operation_count() const {
  std::size_t n = 0;
  for (const PatchMorph& p : patches) n += p.transformation.log.size();
  return n;
}

std::vector<double> patch_sizes(const SurfaceMorph& morph) {
  std::vector<double> sizes;
  for (const PatchMorph& p : morph.patches) sizes.push_back(p.problem.morph_vertex_count());
  return sizes;
}

double end_shapes_diagonal(const SurfaceMorph& morph) {
  Vec3 lo[2], hi[2];
  for (int side = 0; side < 2; ++side) {
    lo[side] = Vec3::Constant(INFINITY);
    hi[side] = Vec3::Constant(-INFINITY);
  }
  for (const MorphVertex& v : morph.vertices) {
    if (v.source_index >= 0) lo[0] = lo[0].cwiseMin(v.source), hi[0] = hi[0].cwiseMax(v.source);
    if (v.target_index >= 0) lo[1] = lo[1].cwiseMin(v.target), hi[1] = hi[1].cwiseMax(v.target);
  }
  return std::max((hi[0] - lo[0]).norm(), (hi[1] - lo[1]).norm());
}

std::vector<Vec3> source_vertex_images(const SurfaceMorph& morph) {
  // The Steiner vertices a layout appends come after the input's own: leave them out.
  const int count =
      morph.source_mesh ? morph.source_mesh->num_vertices() : morph.source_vertex_count;
  std::vector<Vec3> images(count);
  for (const MorphVertex& v : morph.vertices)
    if (v.source_index >= 0 && v.source_index < count) images[v.source_index] = v.target;
  return images;
}

bool is_single_disk(const SurfaceMorph& morph) {
  if (morph.patches.size() != 1) return false;
  const std::vector<int>& ids = morph.patches.front().global_ids;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] != static_cast<int>(i)) return false;
  return ids.size() == morph.vertices.size();
}

void defer_removals_globally(std::vector<MorphVertex>& vertices, int min_vertices) {
  std::vector<int> removals, insertions;
  int count = 0;
  for (int v = 0; v < static_cast<int>(vertices.size()); ++v) {
    const MorphVertex& mv = vertices[v];
    if (mv.source_index >= 0) ++count;
    if (mv.source_index >= 0 && mv.target_index < 0) removals.push_back(v);
    if (mv.source_index < 0) insertions.push_back(v);
  }
  auto by_removal = [&](int a, int b) {
    return vertices[a].removal != vertices[b].removal ? vertices[a].removal < vertices[b].removal
                                                      : a < b;
  };
  auto by_insertion = [&](int a, int b) {
    return vertices[a].insertion != vertices[b].insertion
               ? vertices[a].insertion < vertices[b].insertion
               : a < b;
  };
  std::sort(removals.begin(), removals.end(), by_removal);
  std::sort(insertions.begin(), insertions.end(), by_insertion);
  std::vector<int> waiting;  // removals that wait for the next VSO, in their order
  std::size_t next_insertion = 0;
  // The next VSO happens: one more vertex, and the waiting removals go as far as the bound lets.
  auto insert_next = [&] {
    const double now = vertices[insertions[next_insertion++]].insertion;
    ++count;
    std::size_t done = 0;
    while (done < waiting.size() && count - 1 >= min_vertices) {
      vertices[waiting[done++]].removal = now;
      --count;
    }
    waiting.erase(waiting.begin(), waiting.begin() + static_cast<std::ptrdiff_t>(done));
  };
  for (int r : removals) {
    // At equal stamps removals run first (the core's event order).
    while (next_insertion < insertions.size() &&
           vertices[insertions[next_insertion]].insertion < vertices[r].removal)
      insert_next();
    if (waiting.empty() && count - 1 >= min_vertices)
      --count;
    else
      waiting.push_back(r);
  }
  while (next_insertion < insertions.size() && !waiting.empty()) insert_next();
}

void build_surface_transformation(SurfaceMorph& morph, const TransformOptions& options,
                                  int threads) {
  if (is_single_disk(morph)) {
    PatchMorph& p = morph.patches.front();
    p.transformation = build_transformation(p.problem, options);
    return;
  }
  TransformOptions patch_options = options;
  patch_options.min_present_vertices = 0;  // kept globally by defer_removals_globally
  parallel_for_largest_first(patch_sizes(morph), threads, [&](std::size_t i) {
    PatchMorph& p = morph.patches[i];
    p.transformation = build_transformation(p.problem, patch_options);
  });
}

}  // namespace metamorph
