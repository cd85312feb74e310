// morph.glb: the frames as read back by tinygltf's parser are exactly the frame files (float32),
// the animation shows one frame per time step, `extract --frames` writes the same bytes as
// `morph --format glb`, and --glb-compress decodes (meshoptimizer's decoder) to the plain file's
// data byte for byte. The independent readers (Khronos validator, three.js, Blender) are in
// tests/gltf_test.sh.

#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "frames/glb_meshopt.h"
#include "frames/gltf_writer.h"
#include "frames/morph_glb.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "pipeline/morph_job.h"
#include "support.h"

namespace metamorph {
namespace {
namespace fs = std::filesystem;

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

tinygltf::Model parse_glb(const std::string& bytes) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  const bool ok = loader.LoadBinaryFromMemory(&model, &error, &warning,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned>(bytes.size()));
  EXPECT_TRUE(ok) << error;
  return model;
}

template <class T>
std::vector<T> accessor_values(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& a = model.accessors[index];
  const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
  const std::size_t width = a.type == TINYGLTF_TYPE_SCALAR ? 1
                            : a.type == TINYGLTF_TYPE_VEC3 ? 3
                                                           : 0;
  std::vector<T> values(a.count * width);
  EXPECT_EQ(v.byteLength, values.size() * sizeof(T));
  std::memcpy(values.data(), model.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset,
              values.size() * sizeof(T));
  return values;
}

class Gltf : public ::testing::Test {
 protected:
  void SetUp() override {
    write_mesh(dir() / "a.off", make_random_closed(400, 11, ClosedShape::blobby));
    write_mesh(dir() / "b.ply", make_random_closed(550, 12, ClosedShape::ellipsoid));
  }
  const fs::path& dir() const { return scratch_.path(); }

  MorphJob job(const std::string& name, bool frame_files, const GlbOptions& options = {}) const {
    MorphJob job;
    job.source = dir() / "a.off";
    job.target = dir() / "b.ply";
    job.output = dir() / name;
    job.frames = 6;
    job.frame_files = frame_files;
    job.glb = true;
    job.glb_options = options;
    return job;
  }

  testing::ScratchFolder scratch_{"metamorph_gltf"};
};

TEST_F(Gltf, EveryMeshIsExactlyItsFrameFileAsFloat32) {
  const MorphJob both = job("both", true);
  const nlohmann::json stats = run_morph_job(both);
  const std::string bytes = file_bytes(both.output / "morph.glb");
  EXPECT_EQ(stats["bytes"]["glb"].get<std::size_t>(), bytes.size());
  const tinygltf::Model model = parse_glb(bytes);
  ASSERT_EQ(model.meshes.size(), 7u);
  ASSERT_EQ(model.nodes.size(), 7u);
  for (int i = 0; i <= 6; ++i) {
    const double t = regular_frame_times(6)[i];
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d", i);
    EXPECT_EQ(model.nodes[i].name, name);
    EXPECT_EQ(model.meshes[i].name, name);
    EXPECT_EQ(model.nodes[i].extras.Get("t").GetNumberAsDouble(), t);
    const TriangleMesh frame = read_mesh(both.output / frame_file_name(both, i, t));
    const tinygltf::Primitive& p = model.meshes[i].primitives.at(0);
    EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
    const std::vector<float> positions = accessor_values<float>(model, p.attributes.at("POSITION"));
    const std::vector<float> normals = accessor_values<float>(model, p.attributes.at("NORMAL"));
    const std::vector<std::uint32_t> indices = accessor_values<std::uint32_t>(model, p.indices);
    ASSERT_EQ(positions.size(), 3u * frame.num_vertices());
    ASSERT_EQ(indices.size(), 3u * frame.num_faces());
    for (int v = 0; v < frame.num_vertices(); ++v)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(positions[3 * v + c], static_cast<float>(frame.positions[v][c])) << name;
    for (int f = 0; f < frame.num_faces(); ++f)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(indices[3 * f + c], static_cast<std::uint32_t>(frame.faces[f][c])) << name;
    for (std::size_t v = 0; v < normals.size(); v += 3)
      ASSERT_NEAR(std::hypot(normals[v], normals[v + 1], normals[v + 2]), 1.0, 1e-6) << name;
  }
}

TEST_F(Gltf, TheAnimationShowsOneFramePerTimeStep) {
  const MorphJob timed = job("timed", false, {.fps = 10.0});
  run_morph_job(timed);
  const tinygltf::Model model = parse_glb(file_bytes(timed.output / "morph.glb"));
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& animation = model.animations[0];
  ASSERT_EQ(animation.channels.size(), 7u);
  // The scale of node k at time s, as a STEP sampler plays it (before its first key: the first).
  auto scale_at = [&](int k, double s) {
    const tinygltf::AnimationChannel& channel = animation.channels[k];
    EXPECT_EQ(channel.target_node, k);
    EXPECT_EQ(channel.target_path, "scale");
    const tinygltf::AnimationSampler& sampler = animation.samplers[channel.sampler];
    EXPECT_EQ(sampler.interpolation, "STEP");
    const std::vector<float> times = accessor_values<float>(model, sampler.input);
    const std::vector<float> scales = accessor_values<float>(model, sampler.output);
    std::size_t key = 0;
    while (key + 1 < times.size() && times[key + 1] <= s) ++key;
    return scales[3 * key];
  };
  for (int i = 0; i <= 6; ++i) {
    for (int k = 0; k <= 6; ++k) EXPECT_EQ(scale_at(k, (i + 0.5) * 0.1), k == i ? 1.0f : 0.0f);
    // At rest (no animation played) only the source is shown.
    EXPECT_EQ(model.nodes[i].scale.empty() ? 1.0 : model.nodes[i].scale[0], i == 0 ? 1.0 : 0.0);
  }
  EXPECT_EQ(scale_at(6, 0.7), 1.0f);  // the last frame stays to the end
  EXPECT_EQ(scale_at(6, 0.05), 0.0f);
}

TEST_F(Gltf, ExtractWritesTheBytesMorphWrote) {
  for (const GlbOptions& options : {GlbOptions{}, GlbOptions{.fps = 24.0, .compress = true}}) {
    const MorphJob glb_only = job(options.compress ? "compressed" : "plain", false, options);
    run_morph_job(glb_only);
    EXPECT_FALSE(fs::exists(glb_only.output / "frame_0000.ply"));
    const LoadedMorph loaded = read_morph_file(glb_only.output / "morph.morph");
    EXPECT_EQ(encode_loaded_morph_glb(loaded, regular_frame_times(6), options, 1),
              file_bytes(glb_only.output / "morph.glb"));
  }
  const fs::path cli_glb = dir() / "cli.glb";
  std::string output;
  ASSERT_EQ(testing::run_cli("extract " + (dir() / "plain" / "morph.morph").string() +
                                 " --frames 6 -o " + cli_glb.string(),
                             output),
            0)
      << output;
  EXPECT_EQ(file_bytes(cli_glb), file_bytes(dir() / "plain" / "morph.glb"));
}

TEST_F(Gltf, CompressedViewsDecodeToThePlainBytes) {
  const MorphJob plain = job("plain", false);
  run_morph_job(plain);
  const std::string plain_bytes = file_bytes(plain.output / "morph.glb");
  const std::string packed = compress_glb_with_meshopt(plain_bytes);
  EXPECT_LT(packed.size(), plain_bytes.size());
  const tinygltf::Model reference = parse_glb(plain_bytes);
  // tinygltf does not decode the extension (and refuses the required one), so the JSON is read
  // here and every view decoded with meshoptimizer's own decoder.
  std::uint32_t json_length;
  std::memcpy(&json_length, packed.data() + 12, 4);
  const nlohmann::json gltf = nlohmann::json::parse(packed.substr(20, json_length));
  const char* bin = packed.data() + 20 + json_length + 8;
  EXPECT_EQ(gltf["extensionsRequired"], nlohmann::json::array({"EXT_meshopt_compression"}));
  ASSERT_EQ(gltf["bufferViews"].size(), reference.bufferViews.size());
  for (std::size_t i = 0; i < reference.bufferViews.size(); ++i) {
    const nlohmann::json& view = gltf["bufferViews"][i];
    const nlohmann::json& ext = view["extensions"]["EXT_meshopt_compression"];
    const std::size_t count = ext["count"], stride = ext["byteStride"];
    std::vector<unsigned char> decoded(count * stride);
    const auto* source =
        reinterpret_cast<const unsigned char*>(bin) + ext["byteOffset"].get<std::size_t>();
    const std::size_t length = ext["byteLength"];
    const int rc = ext["mode"] == "INDICES"
                       ? meshopt_decodeIndexSequence(decoded.data(), count, stride, source, length)
                       : meshopt_decodeVertexBuffer(decoded.data(), count, stride, source, length);
    ASSERT_EQ(rc, 0) << "view " << i;
    const tinygltf::BufferView& original = reference.bufferViews[i];
    EXPECT_EQ(view.value("byteOffset", std::size_t{0}), original.byteOffset);
    ASSERT_EQ(decoded.size(), original.byteLength);
    EXPECT_EQ(std::memcmp(decoded.data(), reference.buffers[0].data.data() + original.byteOffset,
                          decoded.size()),
              0)
        << "view " << i;
  }
}

TEST_F(Gltf, RefusesABadFrameRateBeforeTheWork) {
  for (double fps : {-1.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e-9})
    EXPECT_THROW(run_morph_job(job("bad", false, {.fps = fps})), UsageError) << fps;
  EXPECT_FALSE(fs::exists(dir() / "bad"));
  std::string output;
  EXPECT_EQ(
      testing::run_cli("morph " + (dir() / "a.off").string() + " " + (dir() / "b.ply").string() +
                           " -o " + (dir() / "x").string() + " --format glb --fps nan",
                       output),
      2)
      << output;
  EXPECT_EQ(
      testing::run_cli("morph " + (dir() / "a.off").string() + " " + (dir() / "b.ply").string() +
                           " -o " + (dir() / "x").string() + " --glb-compress",
                       output),
      2)
      << output;
  EXPECT_NE(output.find("add glb to --format"), std::string::npos) << output;
}

}  // namespace
}  // namespace metamorph
