#pragma once
// Helpers shared by the tests: running the pipeline in memory and checking its invariants.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "frames/frame_builder.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "pipeline/disk_pair.h"
#include "pipeline/input_mesh.h"
#include "pipeline/patch_pipeline.h"

namespace metamorph::testing {

/// Path of a mesh in ../shared/models, or empty when that folder is not there.
std::filesystem::path shared_model(const std::string& name);

/// Path of a checker in ../shared/tools (or $METAMORPH_SHARED_TOOLS, for worktrees beside
/// another checkout), or empty when it is not there or /usr/bin/python3 is missing.
std::filesystem::path shared_tool(const std::string& name);

/// A disk pair through the one patch pipeline: embed_disk_pair, match_patches,
/// make_surface_morph, build_surface_transformation (one patch, local ids = global ids).
struct PipelineRun {
  InputMesh source;
  InputMesh target;
  SurfacePair pair;
  SurfaceMorph morph;
  const PatchPair& patch() const { return pair.patches.front(); }
  const VertexMatching& matching() const { return patch().matching; }
  const MorphProblem& problem() const { return morph.patches.front().problem; }
  const Transformation& transformation() const { return morph.patches.front().transformation; }
};

PipelineRun run_pipeline(InputMesh source, InputMesh target,
                         const std::optional<std::vector<VertexPair>>& pairs,
                         const PriorityControl& control, CheckLevel check,
                         Interpolation interpolation = Interpolation::linear);

struct ClosedRun {
  InputMesh source;  ///< as given (unrefined)
  InputMesh target;
  SurfacePair pair;
  SurfaceMorph morph;
};

/// A generated closed genus-0 mesh (make_random_closed) as an input named `name`.
InputMesh closed(int n, std::uint64_t seed, ClosedShape shape, const std::string& name);

/// The closed-mesh pipeline in memory, with exact checks of every patch embedding.
ClosedRun run_closed_pipeline(InputMesh source, InputMesh target,
                              const std::optional<std::vector<VertexPair>>& pairs,
                              const PriorityControl& control, CheckLevel check,
                              Interpolation interpolation = Interpolation::linear, int threads = 0);

/// The same with every layout option (--features, ...).
ClosedRun run_closed_pipeline(InputMesh source, InputMesh target,
                              const ClosedLayoutOptions& options, const PriorityControl& control,
                              CheckLevel check,
                              Interpolation interpolation = Interpolation::linear);

/// Frame 0 == source and frame 1 == target exactly; every frame of an N-frame run a 2-manifold
/// of the source's genus g and b boundary loops (Euler characteristic 2 - 2g - b; closed: no
/// crack) with vertex count in
/// [min(m, n), m + n - k] (m, n with Steiner vertices); frame i of N == frame 2i of 2N.
void expect_closed_morph_invariants(const ClosedRun& run, int frames,
                                    const FrameOptions& options = {});

/// Every distinct operation stamp of every patch (or `limit` of them, evenly spread): the glued
/// surface right after it is a 2-manifold of the source's genus and boundary loops (closed: the
/// patches agree on their shared sides).
void expect_closed_after_every_operation(const ClosedRun& run, std::size_t limit = 0);

/// Same positions (bit for bit, same order) and the same faces up to rotation and order
/// (metamorph::same_mesh; same_faces is metamorph::same_faces, both in mesh/mesh_topology.h).
bool identical(const TriangleMesh& a, const TriangleMesh& b);
using metamorph::same_faces;

/// Checks frame 0 == source and frame at 1 == target exactly, every frame of an N-frame run a
/// valid disk with vertex count in [min(m, n), m + n - k], and frame i of N == frame 2i of 2N.
void expect_morph_invariants(const PipelineRun& run, int frames,
                             const Geomorph* geomorph = nullptr);

/// A fresh folder under the system temp folder, named after the running test and the process,
/// removed when it goes out of scope.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& prefix);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Runs the CLI; returns the exit code, stdout+stderr in `output`.
int run_cli(const std::string& arguments, std::string& output);

/// The integer in environment variable `name`, or `fallback` when it is unset or empty (the
/// soaks' sizes and seeds).
long long env_or(const char* name, long long fallback);

/// Runs /usr/bin/python3 SCRIPT ARGS...; returns the exit code, stdout+stderr in `output`.
int run_python(const std::filesystem::path& script, const std::vector<std::filesystem::path>& args,
               std::string& output);

/// Distance from p to the closed triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace metamorph::testing
