// The compact morph file: every frame rebuilt from it is the frame `metamorph morph` wrote (bit
// for bit, for disks and closed meshes, with and without geomorphs and the second pass), and a
// damaged file is refused with one clear error naming it.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "frames/morph_file.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "pipeline/morph_job.h"
#include "support.h"

namespace metamorph {
namespace {
namespace fs = std::filesystem;

class MorphFile : public ::testing::Test {
 protected:
  void SetUp() override {
    write_mesh(dir() / "disk_a.obj", make_random_disk(300, 3));
    write_mesh(dir() / "disk_b.off", make_random_disk(420, 4));
    write_mesh(dir() / "closed_a.off", make_random_closed(500, 5, ClosedShape::blobby));
    write_mesh(dir() / "closed_b.ply", make_random_closed(650, 6, ClosedShape::ellipsoid));
  }
  const fs::path& dir() const { return scratch_.path(); }

  /// Runs a job with 8 frames and checks every frame against the one rebuilt from its file.
  void expect_frames_rebuilt(MorphJob job) {
    job.frames = 8;
    job.output = dir() / "out";
    job.force = true;  // one folder for every option combination
    const nlohmann::json stats = run_morph_job(job);
    EXPECT_GT(stats["bytes"]["morph_file"].get<long long>(), 0);
    const LoadedMorph loaded = read_morph_file(job.output / "morph.morph");
    EXPECT_EQ(loaded.options.geomorph, job.geomorph);
    EXPECT_EQ(loaded.options.second_pass, job.second_pass);
    for (int i = 0; i <= 8; ++i) {
      const double t = i == 8 ? 1.0 : i / 8.0;
      const TriangleMesh written = read_mesh(job.output / frame_file_name(job, i, t));
      const TriangleMesh rebuilt = loaded.frame_at(t).mesh;
      EXPECT_EQ(rebuilt.positions, written.positions) << "t=" << t;
      EXPECT_EQ(rebuilt.faces, written.faces) << "t=" << t;
    }
    // A time between the frames works too (and is what the job would write for it).
    const Frame between = loaded.frame_at(0.3717);
    EXPECT_NO_THROW(validate_mesh(between.mesh, "frame"));
  }

  testing::ScratchFolder scratch_{"metamorph_morph_file"};
};

TEST_F(MorphFile, RebuildsEveryFrameOfADisk) {
  MorphJob job;
  job.source = dir() / "disk_a.obj";
  job.target = dir() / "disk_b.off";
  expect_frames_rebuilt(job);
}

TEST_F(MorphFile, RebuildsEveryFrameOfClosedMeshesWithEveryOption) {
  for (const bool geomorph : {true, false})
    for (const bool second_pass : {true, false}) {
      MorphJob job;
      job.source = dir() / "closed_a.off";
      job.target = dir() / "closed_b.ply";
      job.geomorph = geomorph;
      job.second_pass = second_pass;
      job.interpolation = Interpolation::rigid;
      SCOPED_TRACE(::testing::Message()
                   << "geomorph " << geomorph << " second pass " << second_pass);
      expect_frames_rebuilt(job);
    }
}

TEST_F(MorphFile, RebuildsTheRealCowToHorse) {
  const fs::path cow = testing::shared_model("cow.off"), horse = testing::shared_model("horse.off");
  if (cow.empty()) GTEST_SKIP() << "../shared/models not present";
  MorphJob job;
  job.source = cow;
  job.target = horse;
  expect_frames_rebuilt(job);
}

TEST_F(MorphFile, RefusesDamagedFilesWithOneClearError) {
  MorphJob job;
  job.source = dir() / "closed_a.off";
  job.target = dir() / "closed_b.ply";
  job.frames = 2;
  job.output = dir() / "out";
  run_morph_job(job);
  std::string bytes;
  {
    std::ifstream in(job.output / "morph.morph", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  auto refused = [&](const std::string& content, const std::string& fragment) {
    const fs::path file = dir() / "bad.morph";
    std::ofstream(file, std::ios::binary) << content;
    try {
      read_morph_file(file);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_NE(message.find(fragment), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  refused("", "not a metamorph morph file");
  refused("ply\nformat ascii 1.0\n", "not a metamorph morph file");
  // Version 4 (compressed, as version 2): zstd's own checksum and sizes find the damage.
  ASSERT_EQ(bytes[8], 6);
  refused(bytes.substr(0, bytes.size() / 2), "corrupt or truncated morph file");
  refused(bytes.substr(0, 40), "corrupt or truncated morph file");
  std::string flipped = bytes;
  flipped[flipped.size() / 3] ^= 0x5a;
  refused(flipped, "corrupt or truncated morph file");
  std::string claims = bytes;
  claims[12] ^= 0x10;  // the image size in the header
  refused(claims, "corrupt or truncated morph file");
  std::string newer = bytes;
  newer[8] = 9;  // the version field
  refused(newer, "version 9");
  // Version 1 (uncompressed, as older metamorphs wrote it): its checksum does.
  write_morph_file(dir() / "v1.morph", read_morph_file(job.output / "morph.morph").morph,
                   {.second_pass_criterion = SecondPassCriterion::aspect_ratio, .version = 1});
  {
    std::ifstream in(dir() / "v1.morph", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(bytes[8], 1);
  refused(bytes.substr(0, bytes.size() / 2), "checksum");
  refused(bytes.substr(0, 40), "checksum");
  flipped = bytes;
  flipped[flipped.size() / 3] ^= 0x5a;
  refused(flipped, "checksum");
  EXPECT_THROW(read_morph_file(dir() / "missing.morph"), InputError);
}

TEST_F(MorphFile, OlderVersionsStillReadToTheSameFrames) {
  // Versions 1 (uncompressed) and 2 (compressed) were written before the second pass by the
  // smallest angle (version 3): they hold, and extract with, the aspect-ratio pass, as they did.
  MorphJob job;
  job.source = dir() / "closed_a.off";
  job.target = dir() / "closed_b.ply";
  job.frames = 4;
  job.output = dir() / "out";
  run_morph_job(job);
  const LoadedMorph v3 = read_morph_file(job.output / "morph.morph");
  EXPECT_EQ(v3.options.version, 6u);
  EXPECT_EQ(v3.options.second_pass_criterion, SecondPassCriterion::smallest_angle);
  const MorphFileOptions aspect{.second_pass_criterion = SecondPassCriterion::aspect_ratio};
  MorphFileOptions as_v1 = aspect, as_v2 = aspect;
  as_v1.version = 1;
  as_v2.version = 2;
  write_morph_file(dir() / "v1.morph", v3.morph, as_v1);
  write_morph_file(dir() / "v2.morph", v3.morph, as_v2);
  EXPECT_THROW(write_morph_file(dir() / "bad.morph", v3.morph, {.version = 2}), UsageError);
  // Rewriting what was read gives the same file: nothing is lost on the way.
  write_morph_file(dir() / "again.morph", v3.morph, {});
  auto content = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(content(dir() / "again.morph"), content(job.output / "morph.morph"));
  const LoadedMorph v1 = read_morph_file(dir() / "v1.morph"),
                    v2 = read_morph_file(dir() / "v2.morph");
  EXPECT_EQ(v1.options.version, 1u);
  EXPECT_EQ(v2.options.version, 2u);
  // Compression (the same content; version 4's overlay glides' section is not in version 1 or 2).
  EXPECT_LT(fs::file_size(dir() / "v2.morph") * 3, fs::file_size(dir() / "v1.morph") * 2);
  SurfaceFrameBuilder by_aspect(
      v1.morph,
      {.second_pass_criterion = SecondPassCriterion::aspect_ratio, .geomorph = &v1.glides});
  int differing = 0;
  for (const double t : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    for (const LoadedMorph* old : {&v1, &v2}) {
      EXPECT_EQ(old->options.second_pass_criterion, SecondPassCriterion::aspect_ratio);
      EXPECT_TRUE(testing::identical(old->frame_at(t).mesh, by_aspect.frame_at(t).mesh)) << t;
    }
    differing += !testing::identical(v1.frame_at(t).mesh, v3.frame_at(t).mesh);
  }
  EXPECT_GT(differing, 0) << "the two passes should differ somewhere on this pair";
}

TEST_F(MorphFile, AVersion3FileReadsWithoutOverlayGlides) {
  // Version 3 was written before the overlay glides (version 4, flags bit 3): it still reads, to
  // the frames it was written with (vertex glides only), and its ends are the inputs.
  MorphJob job;
  job.source = dir() / "closed_a.off";
  job.target = dir() / "closed_b.ply";
  job.frames = 2;
  job.output = dir() / "out3";
  run_morph_job(job);
  const LoadedMorph v4 = read_morph_file(job.output / "morph.morph");
  ASSERT_FALSE(v4.glides.overlays.empty());
  MorphFileOptions as_v3 = v4.options;
  as_v3.version = 3;
  write_morph_file(dir() / "v3.morph", v4.morph, as_v3);
  const LoadedMorph v3 = read_morph_file(dir() / "v3.morph");
  EXPECT_EQ(v3.options.version, 3u);
  EXPECT_TRUE(v3.glides.overlays.empty() || v3.glides.overlays.front().empty());
  const SurfaceGeomorph plain = compute_geomorphs(v4.morph, {.window = 0.1, .overlays = false});
  SurfaceFrameBuilder vertex_glides(v4.morph, {.flat_overlay_swaps = false, .geomorph = &plain});
  for (const double t : {0.0, 0.3, 0.5, 0.9, 1.0})
    EXPECT_TRUE(testing::identical(v3.frame_at(t).mesh, vertex_glides.frame_at(t).mesh)) << t;
  for (const double t : {0.0, 1.0})
    EXPECT_TRUE(testing::identical(v3.frame_at(t).mesh, v4.frame_at(t).mesh)) << t;
}

TEST_F(MorphFile, ExtractWritesTheSameBytesAsMorph) {
  std::string out;
  const std::string base = "morph " + (dir() / "closed_a.off").string() + " " +
                           (dir() / "closed_b.ply").string() + " -o " + (dir() / "cli").string() +
                           " --frames 4 -q --morph-file " + (dir() / "copy.morph").string();
  ASSERT_EQ(testing::run_cli(base, out), 0) << out;
  ASSERT_TRUE(fs::exists(dir() / "copy.morph"));
  for (const char* t : {"0", "0.25", "0.75", "1"}) {
    const fs::path extracted = dir() / (std::string("x") + t + ".ply");
    ASSERT_EQ(testing::run_cli("extract " + (dir() / "copy.morph").string() + " --at " + t +
                                   " -o " + extracted.string(),
                               out),
              0)
        << out;
    const int index = std::string(t) == "0"      ? 0
                      : std::string(t) == "0.25" ? 1
                      : std::string(t) == "0.75" ? 3
                                                 : 4;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.ply", index);
    std::ifstream a(extracted, std::ios::binary), b(dir() / "cli" / name, std::ios::binary);
    const std::string x((std::istreambuf_iterator<char>(a)), {}),
        y((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(x, y) << t;
  }
  // Bad usage and bad files: exit 2 and 1, one line, nothing written.
  const std::string extract = "extract " + (dir() / "copy.morph").string();
  EXPECT_EQ(testing::run_cli(extract + " --at 1.5 -o " + (dir() / "y.ply").string(), out), 2);
  EXPECT_EQ(testing::run_cli("extract " + (dir() / "nothing.morph").string() + " --at 0.5 -o " +
                                 (dir() / "y.ply").string(),
                             out),
            1);
  EXPECT_NE(out.find("nothing.morph"), std::string::npos) << out;
  EXPECT_EQ(testing::run_cli(extract + " --at 0.5 -o " + (dir() / "y.stl").string(), out), 1);
  EXPECT_EQ(testing::run_cli(extract + " --at 0.5 -o " + (dir() / "y.xyz").string(), out), 1);
  EXPECT_FALSE(fs::exists(dir() / "y.ply"));
  EXPECT_FALSE(fs::exists(dir() / "y.stl"));
  // The overlay baseline has no log to store.
  EXPECT_EQ(
      testing::run_cli("morph " + (dir() / "closed_a.off").string() + " " +
                           (dir() / "closed_b.ply").string() + " -o " + (dir() / "ov").string() +
                           " --method overlay -q --morph-file " + (dir() / "o.morph").string(),
                       out),
      2);
}

double distance_to_mesh(const Vec3& p, const TriangleMesh& mesh) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : mesh.faces)
    best = std::min(best, testing::point_triangle_distance(
                              p, mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]));
  return best;
}

std::vector<Vec3> read_point_lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Vec3> points;
  for (double x, y, z; in >> x >> y >> z;) points.emplace_back(x, y, z);
  return points;
}

// `extract --source-to-target` and the folder's source_to_target.txt: the map the shared
// correspondence checker reads. Every given pair
// lands exactly on its partner, and every source vertex of the input (no Steiner vertex) on the
// target surface, for a closed pair with pairs and an automatic disk pair.
TEST_F(MorphFile, SourceToTargetMapSendsPairsOntoTheirPartnersAndEveryVertexOntoTheTarget) {
  std::string out;
  const std::string closed =
      (dir() / "closed_a.off").string() + " " + (dir() / "closed_b.ply").string();
  ASSERT_EQ(testing::run_cli("match " + closed + " -o " + (dir() / "match").string(), out), 0)
      << out;
  const fs::path pairs = dir() / "match" / "pairs.txt";
  ASSERT_EQ(testing::run_cli("morph " + closed + " -o " + (dir() / "closed").string() +
                                 " --frames 2 -q --pairs " + pairs.string(),
                             out),
            0)
      << out;
  const fs::path disks_out = dir() / "disks";
  ASSERT_EQ(testing::run_cli("morph " + (dir() / "disk_a.obj").string() + " " +
                                 (dir() / "disk_b.off").string() + " -o " + disks_out.string() +
                                 " --frames 2 -q",
                             out),
            0)
      << out;
  struct MapCase {
    fs::path folder, source, target;
  };
  for (const MapCase& c :
       {MapCase{dir() / "closed", dir() / "closed_a.off", dir() / "closed_b.ply"},
        MapCase{disks_out, dir() / "disk_a.obj", dir() / "disk_b.off"}}) {
    const fs::path map = c.folder / "map.txt";
    ASSERT_EQ(testing::run_cli("extract " + (c.folder / "morph.morph").string() +
                                   " --source-to-target -o " + map.string(),
                               out),
              0)
        << out;
    // `morph` writes the same map into its folder (for scripts and the shared checker).
    auto bytes_of = [](const fs::path& file) {
      std::ifstream in(file, std::ios::binary);
      return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    EXPECT_EQ(bytes_of(c.folder / "source_to_target.txt"), bytes_of(map)) << c.folder;
    const TriangleMesh source = read_mesh(c.source), target = read_mesh(c.target);
    const std::vector<Vec3> images = read_point_lines(map);
    ASSERT_EQ(images.size(), static_cast<std::size_t>(source.num_vertices())) << c.folder;
    Vec3 lo = target.positions[0], hi = lo;
    for (const Vec3& p : target.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double diagonal = (hi - lo).norm();
    for (int v = 0; v < source.num_vertices(); v += 7)
      EXPECT_LT(distance_to_mesh(images[v], target), 1e-9 * diagonal) << c.folder << " " << v;
  }
  std::ifstream pair_lines(pairs);
  const std::vector<Vec3> images = read_point_lines(dir() / "closed" / "map.txt");
  const TriangleMesh target = read_mesh(dir() / "closed_b.ply");
  int checked = 0;
  for (std::string line; std::getline(pair_lines, line);) {
    std::istringstream words(line.substr(0, line.find('#')));
    int a = 0, b = 0;
    if (!(words >> a >> b)) continue;
    EXPECT_EQ(images[a], target.positions[b]) << a << " -> " << b;
    ++checked;
  }
  EXPECT_GE(checked, 4);
  // Usage: a map is no frame.
  EXPECT_EQ(testing::run_cli("extract " + (disks_out / "morph.morph").string() +
                                 " --source-to-target --at 0.5 -o " + (dir() / "z.txt").string(),
                             out),
            2);
  EXPECT_FALSE(fs::exists(dir() / "z.txt"));
}

}  // namespace
}  // namespace metamorph
