#pragma once
// Helpers shared by the tests: running the pipeline in memory and checking its invariants.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/morph_pipeline.h"

namespace metamorph::testing {

/// Path of a mesh in ../shared/models, or empty when that folder is not there.
std::filesystem::path shared_model(const std::string& name);

struct PipelineRun {
  InputMesh source;
  InputMesh target;
  DiskPatchPair pair;
  VertexMatching matching;
  MorphProblem problem;
  Transformation transformation;
};

PipelineRun run_pipeline(InputMesh source, InputMesh target,
                         const std::optional<std::vector<VertexPair>>& pairs,
                         const PriorityControl& control, CheckLevel check,
                         Interpolation interpolation = Interpolation::linear);

/// Same faces up to rotation of each face and order of the list.
bool same_faces(std::vector<Face> a, std::vector<Face> b);

/// Checks frame 0 == source and frame at 1 == target exactly, every frame of an N-frame run a
/// valid disk with vertex count in [min(m, n), m + n - k], and frame i of N == frame 2i of 2N.
void expect_morph_invariants(const PipelineRun& run, int frames);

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

}  // namespace metamorph::testing
