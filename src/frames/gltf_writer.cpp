#include "frames/gltf_writer.h"

// Debian builds tinygltf as a shared library (libtinygltf.so, with its stb and nlohmann-json
// dependencies inside), so this file only includes the declarations; no
// TINYGLTF_IMPLEMENTATION is compiled here.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>
#include <streambuf>

#include "core/errors.h"
#include "frames/glb_meshopt.h"

namespace metamorph {
namespace {

/// Appends `count` values to the file's one buffer as a new buffer view and returns its index.
/// Every value type here is 4 bytes wide, so each view starts 4-byte aligned as glTF requires.
template <class T>
int append_view(tinygltf::Model& model, const T* values, std::size_t count, int target) {
  static_assert(sizeof(T) == 4);
  std::vector<unsigned char>& data = model.buffers.front().data;
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = count * sizeof(T);
  view.target = target;
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values, view.byteLength);
  model.bufferViews.push_back(std::move(view));
  return static_cast<int>(model.bufferViews.size()) - 1;
}

/// An accessor of `count` elements of `width` components on buffer view `view`; `values` (if
/// given, float data) sets min and max per component, which glTF requires for POSITION and
/// animation inputs.
int add_accessor(tinygltf::Model& model, int view, int component_type, int type, std::size_t count,
                 int width, const float* values = nullptr) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.count = count;
  if (values) {
    accessor.minValues.assign(width, HUGE_VAL);
    accessor.maxValues.assign(width, -HUGE_VAL);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < width; ++c) {
        const double v = values[i * width + c];
        accessor.minValues[c] = std::min(accessor.minValues[c], v);
        accessor.maxValues[c] = std::max(accessor.maxValues[c], v);
      }
  }
  model.accessors.push_back(std::move(accessor));
  return static_cast<int>(model.accessors.size()) - 1;
}

tinygltf::Value t_extras(double t) {
  return tinygltf::Value(tinygltf::Value::Object{{"t", tinygltf::Value(t)}});
}

/// An ostream appending to a string reserved for the whole file: an ostringstream would double
/// its buffer as it grows and then copy it out, several times the file in memory at once.
class StringSink : public std::streambuf {
 public:
  explicit StringSink(std::string& out) : out_(out) {}

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) out_.push_back(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_.append(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  std::string& out_;
};

/// Mesh and node frame_NNNN for frame k; the node is shown (scale 1) at rest only for frame 0,
/// so a viewer that does not play the animation shows the source. The frame's arrays are
/// released once they are in the buffer.
void add_frame(tinygltf::Model& model, std::size_t k, GlbFrame&& frame) {
  const std::size_t vertices = frame.positions.size() / 3;
  const int positions = add_accessor(
      model,
      append_view(model, frame.positions.data(), frame.positions.size(),
                  TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices, 3, frame.positions.data());
  const int normals = add_accessor(
      model,
      append_view(model, frame.normals.data(), frame.normals.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices, 3);
  const int indices = add_accessor(model,
                                   append_view(model, frame.indices.data(), frame.indices.size(),
                                               TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                   frame.indices.size(), 1);

  char name[32];
  std::snprintf(name, sizeof name, "frame_%04zu", k);
  tinygltf::Primitive primitive;
  primitive.attributes = {{"POSITION", positions}, {"NORMAL", normals}};
  primitive.indices = indices;
  primitive.material = 0;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(primitive));
  mesh.extras = t_extras(frame.t);
  model.meshes.push_back(std::move(mesh));

  tinygltf::Node node;
  node.name = name;
  node.mesh = static_cast<int>(k);
  if (k > 0) node.scale = {0.0, 0.0, 0.0};
  node.extras = t_extras(frame.t);
  model.nodes.push_back(std::move(node));
  frame = GlbFrame{};
}

/// Node k's scale track: shown from k * step to (k + 1) * step, hidden before and after (the
/// last frame stays shown to the end). Keys at 0 too, so that a looping player that restarts at
/// 0 hides the frame again (before its first key a track holds its first value).
void add_visibility_track(tinygltf::Model& model, tinygltf::Animation& animation, std::size_t k,
                          std::size_t frame_count, double step) {
  const float shown_from = static_cast<float>(static_cast<double>(k) * step);
  const float shown_until = static_cast<float>(static_cast<double>(k + 1) * step);
  std::vector<float> times = {0.0f};
  if (shown_from > 0.0f) times.push_back(shown_from);
  times.push_back(shown_until);
  const bool last = k + 1 == frame_count;
  std::vector<float> scales;
  for (float time : times) {
    const float s = time >= shown_from && (time < shown_until || last) ? 1.0f : 0.0f;
    scales.insert(scales.end(), {s, s, s});
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = add_accessor(model, append_view(model, times.data(), times.size(), 0),
                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, times.size(), 1,
                               times.data());
  sampler.output = add_accessor(model, append_view(model, scales.data(), scales.size(), 0),
                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, times.size(), 3);
  sampler.interpolation = "STEP";
  animation.samplers.push_back(std::move(sampler));
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
  channel.target_node = static_cast<int>(k);
  channel.target_path = "scale";
  animation.channels.push_back(std::move(channel));
}

tinygltf::Material surface_material() {
  tinygltf::Material material;
  material.name = "metamorph";
  material.pbrMetallicRoughness.baseColorFactor = {0.8, 0.8, 0.8, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.6;
  material.doubleSided = true;  // open (disk) morphs show their back side
  return material;
}

}  // namespace

GlbFrame make_glb_frame(double t, const TriangleMesh& mesh) {
  GlbFrame frame;
  frame.t = t;
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (const Face& f : mesh.faces) {
    // Area-weighted: the cross product's length is twice the triangle's area.
    const Vec3 n = (mesh.positions[f[1]] - mesh.positions[f[0]])
                       .cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
    for (int v : f) normals[v] += n;
    for (int v : f) frame.indices.push_back(static_cast<std::uint32_t>(v));
  }
  frame.positions.reserve(3 * mesh.positions.size());
  frame.normals.reserve(3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int c = 0; c < 3; ++c) frame.positions.push_back(static_cast<float>(mesh.positions[v][c]));
    const double length = normals[v].norm();
    const Vec3 n =
        length > 0.0 && std::isfinite(length) ? Vec3(normals[v] / length) : Vec3::UnitZ();
    for (int c = 0; c < 3; ++c) frame.normals.push_back(static_cast<float>(n[c]));
  }
  return frame;
}

double glb_frame_seconds(const GlbOptions& options, std::size_t frame_count) {
  // The bounds keep every key time a distinct finite float32.
  if (options.fps != 0.0 && !(options.fps >= 1e-3 && options.fps <= 1e6))
    throw UsageError("--fps must be a number of frames per second in [0.001, 1000000]");
  return options.fps > 0.0 ? 1.0 / options.fps
                           : kDefaultGlbSeconds / static_cast<double>(frame_count);
}

std::string encode_morph_glb(std::vector<GlbFrame> frames, const GlbOptions& options) {
  if (frames.empty()) throw InternalError("encode_morph_glb: no frames");
  const double step = glb_frame_seconds(options, frames.size());
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "metamorph";
  model.buffers.emplace_back();
  std::size_t bytes = 0;
  for (const GlbFrame& f : frames)
    bytes += 4 * (f.positions.size() + f.normals.size() + f.indices.size()) + 48;  // 48: track
  model.buffers.front().data.reserve(bytes);
  model.materials.push_back(surface_material());
  tinygltf::Scene scene;
  scene.name = "morph";
  tinygltf::Animation animation;
  animation.name = "morph";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    add_frame(model, k, std::move(frames[k]));
    scene.nodes.push_back(static_cast<int>(k));
  }
  for (std::size_t k = 0; k < frames.size(); ++k)
    add_visibility_track(model, animation, k, frames.size(), step);
  scene.extras = tinygltf::Value(
      tinygltf::Value::Object{{"frames", tinygltf::Value(static_cast<int>(frames.size()))},
                              {"seconds_per_frame", tinygltf::Value(step)}});
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  model.animations.push_back(std::move(animation));

  std::string glb;
  glb.reserve(bytes + 512 * frames.size() + 4096);  // the JSON: about 400 bytes per frame
  StringSink sink(glb);
  std::ostream out(&sink);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true) ||
      !out)
    throw InternalError("tinygltf could not serialize the morph");
  model = tinygltf::Model{};
  return options.compress ? compress_glb_with_meshopt(glb) : glb;
}

}  // namespace metamorph
