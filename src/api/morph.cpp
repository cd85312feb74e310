// The public morph API (metamorph/morph.h) on the pipeline: prepare_morph is the CLI's
// preparation (pipeline/morph_preparation.h) on in-memory meshes, and a Morph is what the
// morph file holds (frames/morph_file.h), so frame(t) is the frame the CLI writes for t.

#include "metamorph/morph.h"

#include "frames/morph_file.h"
#include "pipeline/input_mesh.h"
#include "pipeline/morph_preparation.h"

namespace metamorph {

struct Morph::Impl {
  LoadedMorph morph;  ///< the surface morph with its log, its frame options and glides
  MorphStats stats;
  std::vector<int> source_to_target;
};

namespace {

PreparationOptions preparation_options(const MorphOptions& options) {
  PreparationOptions out;
  if (!options.pairs.empty()) out.pairs = options.pairs;
  out.features = options.features;
  out.control = priority_control_preset(options.priority_preset);
  out.interpolation = options.interpolation;
  out.check_level = options.check ? CheckLevel::local : CheckLevel::none;
  out.geomorph = options.geomorph;
  out.geomorph_window = options.geomorph_window;
  out.threads = options.threads;
  return out;
}

/// Matched input vertices (Steiner vertices of the refined meshes left out).
std::vector<int> matched_vertices(const SurfaceMorph& morph) {
  const int m = morph.source_mesh ? morph.source_mesh->num_vertices() : morph.source_vertex_count;
  const int n = morph.target_mesh ? morph.target_mesh->num_vertices() : morph.target_vertex_count;
  std::vector<int> out(m, -1);
  for (const MorphVertex& v : morph.vertices)
    if (v.source_index >= 0 && v.source_index < m && v.target_index >= 0 && v.target_index < n)
      out[v.source_index] = v.target_index;
  return out;
}

}  // namespace

Morph::Morph(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

TriangleMesh Morph::frame(double t) const {
  if (!(t >= 0.0 && t <= 1.0)) throw UsageError("t = " + std::to_string(t) + " is outside [0, 1]");
  return impl_->morph.frame_at(t).mesh;
}

const MorphStats& Morph::stats() const { return impl_->stats; }

const std::vector<int>& Morph::source_to_target() const { return impl_->source_to_target; }

void Morph::save(const std::filesystem::path& file) const {
  write_morph_file(file, impl_->morph.morph, impl_->morph.options,
                   impl_->morph.options.geomorph ? &impl_->morph.glides : nullptr);
}

Morph prepare_morph(const TriangleMesh& source, const TriangleMesh& target,
                    const MorphOptions& options) {
  if (!(options.geomorph_window >= 0.0 && options.geomorph_window <= 1.0))
    throw UsageError("geomorph_window must be in [0, 1]");
  const InputMesh in_source = make_input_mesh(source, "source");
  const InputMesh in_target = make_input_mesh(target, "target");
  PreparedMorph prepared =
      prepare_surface_morph(in_source, in_target, preparation_options(options));
  auto impl = std::make_shared<Morph::Impl>();
  impl->source_to_target = matched_vertices(prepared.morph);
  impl->stats = std::move(prepared.stats);
  impl->morph.options = {.second_pass = options.second_pass,
                         .geomorph = options.geomorph,
                         .geomorph_window = options.geomorph_window};
  impl->morph.glides = std::move(*prepared.glides);
  impl->morph.trajectories = std::move(prepared.trajectories);
  impl->morph.morph = std::move(prepared.morph);
  return Morph(std::move(impl));
}

Morph read_morph(const std::filesystem::path& file) {
  auto impl = std::make_shared<Morph::Impl>();
  impl->morph = read_morph_file(file);
  const SurfaceMorph& morph = impl->morph.morph;
  impl->stats.operations = static_cast<long long>(morph.operation_count());
  impl->stats.matched_vertices = morph.matched_vertices;
  impl->stats.source.vertices = morph.source_vertex_count;
  impl->stats.target.vertices = morph.target_vertex_count;
  impl->stats.interpolation = interpolation_name(morph.motion->interpolation);
  impl->stats.interpolation_requested = impl->stats.interpolation;
  impl->stats.surface = morph.patches.size() > 1 ? "closed" : "disk";
  return Morph(std::move(impl));
}

}  // namespace metamorph
