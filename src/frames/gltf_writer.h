#pragma once
// The whole morph as one binary glTF file (.glb) that any glTF viewer plays: one triangle mesh
// per frame (float32 positions, per-vertex normals, uint32 indices: exactly the frame's vertices
// and triangles), each on its own node named frame_NNNN with the frame's t in its extras, and one
// animation that shows frame i during its time step and hides every other frame. Visibility is a
// STEP-interpolated node scale of 1 or 0: a visibility property (KHR_node_visibility) is not
// played by most viewers yet, scale is played by all of them. Written with tinygltf (Debian's
// libtinygltf-dev), optionally compressed with meshoptimizer (frames/glb_meshopt.h).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Length of the animation when no frame rate is given: the whole morph plays in this time.
inline constexpr double kDefaultGlbSeconds = 2.0;

struct GlbOptions {
  /// Frames per second of the animation; 0: all frames in kDefaultGlbSeconds.
  double fps = 0.0;
  /// EXT_meshopt_compression on every buffer view (lossless; frames/glb_meshopt.h).
  bool compress = false;
};

/// One frame in the file's own types, made right after the frame is built so that the meshes
/// need not be kept as doubles until the file is written.
struct GlbFrame {
  double t = 0.0;
  std::vector<float> positions;        ///< x y z per vertex
  std::vector<float> normals;          ///< unit x y z per vertex
  std::vector<std::uint32_t> indices;  ///< a b c per triangle
};

/// The frame's positions as float32 and its per-vertex normals (area-weighted face normals;
/// a vertex of zero area, which a valid frame has not, gets (0, 0, 1) so the file stays valid).
/// \pre the mesh has at least one face
GlbFrame make_glb_frame(double t, const TriangleMesh& mesh);

/// Seconds each frame is shown: 1 / fps, or kDefaultGlbSeconds / frame_count for fps 0.
/// \throw UsageError for an fps that is negative, NaN or infinite (named as --fps)
double glb_frame_seconds(const GlbOptions& options, std::size_t frame_count);

/// The .glb file's bytes: frames in the given order, frame i shown from i * step to (i + 1) *
/// step (the last one stays until the end). The bytes depend on the frames and options alone.
/// `frames` is consumed (each frame's arrays are released once copied into the file's buffer).
/// \pre frames is not empty
/// \throw UsageError as glb_frame_seconds
std::string encode_morph_glb(std::vector<GlbFrame> frames, const GlbOptions& options);

}  // namespace metamorph
