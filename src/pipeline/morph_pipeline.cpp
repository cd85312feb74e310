#include "pipeline/morph_pipeline.h"

#include <Eigen/SVD>
#include <algorithm>
#include <string>

#include "core/errors.h"
#include "embedding/surface_map.h"
#include "mesh/mesh_io.h"
#include "priority/priority_calculation.h"

namespace metamorph {
namespace {

void require_disk(const InputMesh& m) {
  const std::size_t loops = m.topology.boundary_loops.size();
  if (loops == 0)
    throw NotSupportedError(
        m.file,
        "closed meshes (no boundary) are not supported yet; this version morphs disks "
        "(one boundary loop)");
  if (loops > 1 || m.topology.genus != 0)
    throw InputError(m.file, "is not a disk: " + std::to_string(loops) + " boundary loops, genus " +
                                 std::to_string(m.topology.genus) +
                                 " (metamorph needs one loop, genus 0)");
}

}  // namespace

InputMesh make_input_mesh(TriangleMesh mesh, const std::filesystem::path& name) {
  InputMesh in;
  in.file = name;
  in.topology = validate_mesh(mesh, name);
  in.mesh = std::move(mesh);
  return in;
}

InputMesh load_input_mesh(const std::filesystem::path& file) {
  return make_input_mesh(read_mesh(file), file);
}

DiskPatchPair embed_disk_pair(const InputMesh& source, const InputMesh& target,
                              const std::optional<std::vector<VertexPair>>& pairs,
                              const std::filesystem::path& pairs_file) {
  require_disk(source);
  require_disk(target);
  DiskCorners corners =
      prepare_disk_corners({&source.mesh, &source.topology, source.file},
                           {&target.mesh, &target.topology, target.file}, pairs, pairs_file);
  DiskDomain domain(corners.source_layout.corner_count());
  Embedding se = embed_disk(source.mesh, corners.source_layout, domain, source.file);
  Embedding te = embed_disk(target.mesh, corners.target_layout, domain, target.file);
  return {std::move(corners), std::move(domain), std::move(se), std::move(te)};
}

VertexMatching match_disk_pair(const InputMesh& source, const InputMesh& target,
                               const DiskPatchPair& pair) {
  return match_vertices(
      {&source.mesh, &pair.corners.source_layout, pair.source_embedding.positions},
      {&target.mesh, &pair.corners.target_layout, pair.target_embedding.positions});
}

MorphProblem make_morph_problem(const InputMesh& source, const InputMesh& target,
                                const DiskPatchPair& pair, const VertexMatching& matching,
                                const PriorityControl& control, Interpolation interpolation) {
  const TriangleMesh& sm = source.mesh;
  const TriangleMesh& tm = target.mesh;
  const int m = sm.num_vertices(), n = tm.num_vertices();
  const SurfaceMap source_map(sm, matching.snapped_source);
  const SurfaceMap target_map(tm, pair.target_embedding.positions);

  MorphProblem p;
  p.source_vertex_count = m;
  p.target_vertex_count = n;
  p.matched_vertices = matching.matched;
  p.interpolation = interpolation;
  p.source_placement = shape_placement(sm.positions);
  p.target_placement = shape_placement(tm.positions);
  if (interpolation == Interpolation::rigid) {
    // Procrustes: the rotation that best maps normalized matched source points onto their
    // normalized target partners (Kabsch, with the reflection removed).
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (int v = 0; v < m; ++v)
      if (const int j = matching.source_to_target[v]; j >= 0)
        covariance +=
            ((tm.positions[j] - p.target_placement.center) / p.target_placement.size) *
            ((sm.positions[v] - p.source_placement.center) / p.source_placement.size).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    p.rotation = Eigen::Quaterniond(svd.matrixU() * d * svd.matrixV().transpose()).normalized();
  }
  p.vertices.resize(m);
  for (int v = 0; v < m; ++v) {
    MorphVertex& mv = p.vertices[v];
    mv.domain = matching.snapped_source[v];
    mv.source = sm.positions[v];
    mv.source_index = v;
    mv.target_index = matching.source_to_target[v];
    mv.target =
        mv.target_index >= 0 ? tm.positions[mv.target_index] : target_map.evaluate(mv.domain);
  }
  std::vector<int> morph_of_target(n, -1);
  for (int j = 0; j < n; ++j) {
    if (matching.target_to_source[j] >= 0) {
      morph_of_target[j] = matching.target_to_source[j];
      continue;
    }
    MorphVertex mv;
    mv.domain = pair.target_embedding.positions[j];
    mv.target = tm.positions[j];
    mv.source = source_map.evaluate(mv.domain);
    mv.target_index = j;
    morph_of_target[j] = static_cast<int>(p.vertices.size());
    p.vertices.push_back(mv);
  }
  p.source_faces = sm.faces;
  p.target_faces.reserve(tm.faces.size());
  for (const Face& f : tm.faces)
    p.target_faces.push_back({morph_of_target[f[0]], morph_of_target[f[1]], morph_of_target[f[2]]});

  auto stamp = [](double s) { return std::max(kEarliestStamp, s); };

  // Vertices: source ascending (VRO order), target descending (VSO order).
  const std::vector<double> sv_measure = vertex_feature_measure(sm);
  std::vector<int> removed;
  for (int v = 0; v < m; ++v)
    if (matching.source_to_target[v] < 0) removed.push_back(v);
  const std::vector<double> sv_priority = normalized_priorities(sv_measure, removed, true);
  for (std::size_t i = 0; i < removed.size(); ++i)
    p.vertices[removed[i]].removal = stamp(control.source_vertices(sv_priority[i]));

  const std::vector<double> tv_measure = vertex_feature_measure(tm);
  std::vector<int> inserted;
  for (int j = 0; j < n; ++j)
    if (matching.target_to_source[j] < 0) inserted.push_back(j);
  const std::vector<double> tv_priority = normalized_priorities(tv_measure, inserted, false);
  for (std::size_t i = 0; i < inserted.size(); ++i)
    p.vertices[morph_of_target[inserted[i]]].insertion =
        stamp(control.target_vertices(tv_priority[i]));

  // Edges: source ascending (dissolve order), target descending (creation order).
  const std::vector<std::array<int, 2>> source_edges = unique_edges(sm);
  const std::vector<double> se_measure = edge_feature_measure(sm, source_edges);
  std::vector<int> all_source(source_edges.size());
  for (std::size_t i = 0; i < all_source.size(); ++i) all_source[i] = static_cast<int>(i);
  const std::vector<double> se_priority = normalized_priorities(se_measure, all_source, true);
  p.source_edge_dissolve = EdgeTable(source_edges.size());
  for (std::size_t e = 0; e < source_edges.size(); ++e)
    p.source_edge_dissolve.set(source_edges[e][0], source_edges[e][1],
                               control.source_edges(se_priority[e]));

  const std::vector<std::array<int, 2>> target_edges = unique_edges(tm);
  const std::vector<double> te_measure = edge_feature_measure(tm, target_edges);
  std::vector<int> all_target(target_edges.size());
  for (std::size_t i = 0; i < all_target.size(); ++i) all_target[i] = static_cast<int>(i);
  const std::vector<double> te_priority = normalized_priorities(te_measure, all_target, false);
  p.target_edge_set = EdgeTable(target_edges.size());
  for (std::size_t e = 0; e < target_edges.size(); ++e) {
    const int a = morph_of_target[target_edges[e][0]], b = morph_of_target[target_edges[e][1]];
    // An edge is not created before both of its ends exist.
    const double s = std::max({stamp(control.target_edges(te_priority[e])), p.vertices[a].insertion,
                               p.vertices[b].insertion});
    p.target_edges.push_back({a, b});
    p.target_edge_creation.push_back(s);
    p.target_edge_set.set(a, b, s);
  }
  return p;
}

}  // namespace metamorph
