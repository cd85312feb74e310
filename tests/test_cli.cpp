// The command-line tool as a user meets it: exit codes, one-line errors naming the file,
// atomic output, stats.json names, --at and --frames.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "support.h"

namespace metamorph::testing {
namespace {
namespace fs = std::filesystem;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    write_mesh(dir_ / "a.obj", make_random_disk(300, 1));
    write_mesh(dir_ / "b.off", make_random_disk(450, 2));
  }
  std::string p(const std::string& name) const { return (dir_ / name).string(); }

  /// A command line that must fail with exit 1 and one line naming `fragment`.
  struct ErrorCase {
    std::string args, fragment;
  };
  static void expect_one_line_errors(const std::vector<ErrorCase>& cases) {
    for (const ErrorCase& c : cases) {
      std::string out;
      EXPECT_EQ(run_cli(c.args, out), 1) << c.args << "\n" << out;
      EXPECT_NE(out.find(c.fragment), std::string::npos) << out;
      EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
    }
  }

  ScratchFolder scratch_{"metamorph_cli"};
  const fs::path& dir_ = scratch_.path();
};

TEST_F(Cli, HelpAndVersion) {
  std::string out;
  EXPECT_EQ(run_cli("--help", out), 0);
  EXPECT_NE(out.find("morph"), std::string::npos);
  EXPECT_EQ(run_cli("--version", out), 0);
  EXPECT_NE(out.find("metamorph"), std::string::npos);
  EXPECT_EQ(run_cli("morph --help", out), 0);
  EXPECT_NE(out.find("--pcf-vs"), std::string::npos);
}

TEST_F(Cli, MorphWritesFramesAndStats) {
  std::string out;
  ASSERT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("out") +
                        " --frames 8 --format obj -q",
                    out),
            0)
      << out;
  for (int i = 0; i <= 8; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.obj", i);
    EXPECT_TRUE(fs::exists(dir_ / "out" / name)) << name;
  }
  std::ifstream in(dir_ / "out" / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(in);
  for (const char* key : {"source", "target", "matched_vertices", "matched_edges", "vro", "vso",
                          "eso_vro", "eso_first_pass", "eso_second_pass", "frames", "seconds"})
    EXPECT_TRUE(stats.contains(key)) << key;
  for (const char* key : {"load", "embed", "match", "schedule", "frames", "total"})
    EXPECT_TRUE(stats["seconds"].contains(key)) << key;
  EXPECT_EQ(stats["frames"].size(), 9u);
  EXPECT_EQ(stats["source"]["vertices"], read_mesh(p("a.obj")).num_vertices());
  // Frame 0 re-read equals the source file bit for bit; the last frame equals the target.
  const TriangleMesh first = read_mesh(dir_ / "out" / "frame_0000.obj");
  EXPECT_EQ(first.positions, read_mesh(p("a.obj")).positions);
  const TriangleMesh last = read_mesh(dir_ / "out" / "frame_0008.obj");
  EXPECT_EQ(last.positions, read_mesh(p("b.off")).positions);
  EXPECT_TRUE(same_faces(last.faces, read_mesh(p("b.off")).faces));
  EXPECT_FALSE(fs::exists(dir_ / "out.tmp-0"));
}

TEST_F(Cli, AtWritesOnlyTheGivenTimesAndMatchesTheSequence) {
  std::string out;
  ASSERT_EQ(
      run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("seq") + " --frames 4 -q", out),
      0)
      << out;
  ASSERT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("at") +
                        " --at 0.25 --at 0.75 -q",
                    out),
            0)
      << out;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "at")) files += e.path().extension() == ".ply";
  EXPECT_EQ(files, 2);
  const TriangleMesh a = read_mesh(dir_ / "at" / "frame_t0.250000.ply");
  const TriangleMesh b = read_mesh(dir_ / "seq" / "frame_0001.ply");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.faces, b.faces);
}

TEST_F(Cli, GeomorphsAreOnByDefaultAndKeepTheEndFrames) {
  write_mesh(dir_ / "s.off", make_random_closed(500, 5, ClosedShape::blobby));
  write_mesh(dir_ / "t.ply", make_random_closed(600, 6, ClosedShape::ellipsoid));
  std::string out;
  for (const char* run : {"glide", "plain"})
    ASSERT_EQ(run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p(run) +
                          // (the per-frame second pass swaps by in-between positions)
                          " --frames 10 -q --no-second-pass" +
                          (std::string(run) == "plain" ? " --no-geomorph" : ""),
                      out),
              0)
        << out;
  nlohmann::json glide, plain;
  std::ifstream(dir_ / "glide" / "stats.json") >> glide;
  std::ifstream(dir_ / "plain" / "stats.json") >> plain;
  EXPECT_TRUE(glide["popping"]["geomorph"].get<bool>());
  EXPECT_FALSE(plain["popping"]["geomorph"].get<bool>());
  EXPECT_EQ(glide["geomorph"]["window"], 0.1);
  EXPECT_EQ(plain["geomorph"], false);
  for (const char* key : {"max", "max_vso", "max_vro", "max_swap", "mean", "p50", "p90", "p99",
                          "max_at_end", "operations", "diagonal"})
    EXPECT_TRUE(glide["popping"].contains(key)) << key;
  // (A VSO's group holds the swaps refining around it, which may pop a little: the vertex
  // itself starts on the surface, Geomorph.PositionsAreContinuousAcrossAnInsertion.)
  EXPECT_LT(glide["popping"]["max_vso"].get<double>(),
            0.5 * plain["popping"]["max_vso"].get<double>());
  EXPECT_GT(plain["popping"]["max_vso"].get<double>(), 0.0);
  EXPECT_LT(glide["popping"]["mean"].get<double>(), plain["popping"]["mean"].get<double>());
  for (const auto& row : glide["frames"])
    for (const char* key : {"min_angle", "aspect", "popping"}) EXPECT_TRUE(row.contains(key));
  EXPECT_TRUE(glide["quality"].contains("min_angle"));
  // Same connectivity and the same end frames; the in-between positions differ.
  for (const char* f : {"frame_0000.ply", "frame_0010.ply"}) {
    const TriangleMesh a = read_mesh(dir_ / "glide" / f), b = read_mesh(dir_ / "plain" / f);
    EXPECT_EQ(a.positions, b.positions) << f;
    EXPECT_EQ(a.faces, b.faces) << f;
  }
  // In between the positions differ; inside an overlay glide's window (frames/overlay_glide.h)
  // the glide's triangles are its overlay, so the connectivity may differ too, with the extra
  // vertices kept under the bound m + n - k.
  const TriangleMesh a = read_mesh(dir_ / "glide" / "frame_0005.ply");
  const TriangleMesh b = read_mesh(dir_ / "plain" / "frame_0005.ply");
  EXPECT_NE(a.positions, b.positions);
  EXPECT_LE(a.num_vertices(), glide["source"]["vertices"].get<int>() +
                                  glide["target"]["vertices"].get<int>() -
                                  glide["matched_vertices"].get<int>());
  EXPECT_GT(glide["popping"]["overlay_glides"]["glides"].get<int>(), 0);
}

TEST_F(Cli, OverlayMethodWritesOneCommonMesh) {
  write_mesh(dir_ / "s.off", make_random_closed(400, 7, ClosedShape::blobby));
  write_mesh(dir_ / "t.ply", make_random_closed(500, 8, ClosedShape::ellipsoid));
  std::string out;
  ASSERT_EQ(run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p("o") +
                        " --method overlay --frames 4 -q",
                    out),
            0)
      << out;
  nlohmann::json stats;
  std::ifstream(dir_ / "o" / "stats.json") >> stats;
  EXPECT_EQ(stats["method"], "overlay");
  const int vertices = stats["overlay"]["vertices"];
  EXPECT_GT(vertices, 400 + 500);
  EXPECT_FALSE(stats.contains("popping"));
  for (int i = 0; i <= 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.ply", i);
    const TriangleMesh m = read_mesh(dir_ / "o" / name);
    EXPECT_EQ(m.num_vertices(), vertices) << name;
    EXPECT_EQ(validate_mesh(m, name).euler_characteristic, 2) << name;
  }
  EXPECT_EQ(
      run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p("x") + " --method merge", out),
      2);
}

TEST_F(Cli, OutputsAreByteIdenticalAcrossRunsAndThreadCounts) {
  write_mesh(dir_ / "s.off", make_random_closed(900, 9, ClosedShape::blobby));
  write_mesh(dir_ / "t.ply", make_random_closed(1100, 10, ClosedShape::ellipsoid));
  // Every file but stats.json (which holds timings) hashed, in name order.
  auto digest = [&](const std::string& folder) {
    std::map<std::string, std::size_t> hashes;
    for (const auto& e : fs::directory_iterator(dir_ / folder)) {
      if (e.path().filename() == "stats.json") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      hashes[e.path().filename().string()] = std::hash<std::string>()(bytes);
    }
    return hashes;
  };
  std::string out;
  for (const char* run : {"one", "two", "again"}) {
    const std::string threads = std::string(run) == "two" ? "2" : "1";
    ASSERT_EQ(run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p(run) +
                          " --frames 12 -q --threads " + threads,
                      out),
              0)
        << out;
  }
  const auto one = digest("one");
  EXPECT_EQ(one.size(), 13u + 2u);  // 13 frames, morph.morph and source_to_target.txt
  EXPECT_EQ(one, digest("two")) << "the thread count changed an output";
  EXPECT_EQ(one, digest("again")) << "a second run changed an output";
}

TEST_F(Cli, BadInputIsOneLineExitOneAndLeavesNoOutput) {
  std::ofstream(p("pairs.txt")) << "# comment\n0 0\n1 1 1\n";
  const std::vector<ErrorCase> cases = {
      {"morph " + p("missing.obj") + " " + p("b.off") + " -o " + p("o1"),
       "missing.obj: no such file"},
      {"morph " + p("a.obj") + " " + p("b.off") + " -o " + p("o3") + " --pairs " + p("pairs.txt"),
       "pairs.txt: line 3"},
      {"morph " + p("a.obj") + " " + p("b.off") + " -o " + p("o4") + " --pairs " + p("nopairs.txt"),
       "nopairs.txt"},
  };
  expect_one_line_errors(cases);
  for (const char* o : {"o1", "o3", "o4"}) EXPECT_FALSE(fs::exists(dir_ / o)) << o;
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(Cli, EndFramesAreTheInputFilesByteForByte) {
  // Faces in the inputs' own order too, for disks and closed meshes, with every interpolation
  // (found by fuzz_pipeline: the last disk frame had the target's faces in another order).
  write_mesh(dir_ / "a.ply", make_random_disk(200, 5));
  write_mesh(dir_ / "b.ply", make_random_disk(300, 6));
  write_mesh(dir_ / "s.ply", make_random_closed(200, 7, ClosedShape::blobby));
  write_mesh(dir_ / "t.ply", make_random_closed(300, 8, ClosedShape::ellipsoid));
  auto bytes = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  int run = 0;
  for (const char* pair : {"a.ply b.ply", "s.ply t.ply"})
    for (const char* interpolation : {"linear", "rigid"}) {
      const std::string names = pair, out = "out" + std::to_string(run++);
      const std::string s = names.substr(0, names.find(' ')), t = names.substr(names.find(' ') + 1);
      std::string log;
      ASSERT_EQ(run_cli("morph " + p(s) + " " + p(t) + " -o " + p(out) +
                            " --frames 3 -q --interpolation " + interpolation,
                        log),
                0)
          << log;
      EXPECT_EQ(bytes(dir_ / out / "frame_0000.ply"), bytes(dir_ / s))
          << pair << " " << interpolation;
      EXPECT_EQ(bytes(dir_ / out / "frame_0003.ply"), bytes(dir_ / t))
          << pair << " " << interpolation;
    }
}

TEST_F(Cli, QuadMeshesAreTriangulatedWithAWarning) {
  // A 12 x 12 grid of quads, as modelling tools write it.
  std::ostringstream obj;
  const int n = 12;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      obj << "v " << i << ' ' << j << ' ' << 0.05 * ((i * j) % 3) << '\n';
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1;
      obj << "f " << a << ' ' << a + 1 << ' ' << a + n + 2 << ' ' << a + n + 1 << '\n';
    }
  std::ofstream(p("quads.obj")) << obj.str();
  std::string out;
  ASSERT_EQ(
      run_cli("morph " + p("quads.obj") + " " + p("b.off") + " -o " + p("out") + " --frames 2 -q",
              out),
      0)
      << out;
  EXPECT_EQ(out, "metamorph: warning: " + p("quads.obj") +
                     ": triangulated 144 polygon faces (up to 4 vertices) into 288 triangles; the "
                     "frames use the triangulated mesh\n");
  nlohmann::json stats;
  std::ifstream(dir_ / "out" / "stats.json") >> stats;
  EXPECT_EQ(stats["source"]["triangulated_polygons"], 144);
  EXPECT_EQ(stats["source"]["faces"], 288);
  EXPECT_EQ(stats["target"]["triangulated_polygons"], 0);
  EXPECT_TRUE(identical(read_mesh(dir_ / "out" / "frame_0000.ply"), read_mesh(p("quads.obj"))))
      << "frame 0 is the triangulated source";
}

TEST_F(Cli, ClosedMeshesMorphAndWriteTheirLayout) {
  write_mesh(dir_ / "s.off", make_random_closed(500, 3, ClosedShape::blobby));
  write_mesh(dir_ / "t.ply", make_random_closed(700, 4, ClosedShape::ellipsoid));
  std::string out;
  ASSERT_EQ(run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p("out") +
                        " --frames 4 --save-layout " + p("layout") + " -q",
                    out),
            0)
      << out;
  nlohmann::json stats;
  std::ifstream(dir_ / "out" / "stats.json") >> stats;
  EXPECT_EQ(stats["surface"], "closed");
  EXPECT_EQ(stats["frames"].size(), 5u);
  EXPECT_TRUE(stats.contains("steiner_vertices"));
  EXPECT_EQ(stats["features"], 0);
  EXPECT_EQ(stats["repartitions"], 0);
  EXPECT_EQ(stats["features_as_corners"], 0);
  const int k = static_cast<int>(stats["corners"].size());
  EXPECT_EQ(stats["patches"], 2 * k - 4);
  for (const char* f :
       {"source_patches.ply", "target_patches.ply", "source_patches.obj", "source_patches.mtl",
        "target_patches.obj", "source_paths.obj", "target_paths.obj", "layout.txt", "pairs.txt"})
    EXPECT_TRUE(fs::exists(dir_ / "layout" / f)) << f;
  std::ifstream ply(dir_ / "layout" / "source_patches.ply");
  const std::string header((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(header.find("property int patch"), std::string::npos);

  // The saved layout goes back in as --pairs and --layout and is realized as given.
  ASSERT_EQ(run_cli("morph " + p("s.off") + " " + p("t.ply") + " -o " + p("again") +
                        " --frames 2 --pairs " + p("layout/pairs.txt") + " --layout " +
                        p("layout/layout.txt") + " --save-layout " + p("layout2") + " -q",
                    out),
            0)
      << out;
  auto triangles = [](const fs::path& file) {
    std::set<std::array<int, 3>> tris;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::array<int, 3> t{};
      ss >> t[0] >> t[1] >> t[2];
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      tris.insert(t);
    }
    return tris;
  };
  EXPECT_EQ(triangles(dir_ / "layout" / "layout.txt"), triangles(dir_ / "layout2" / "layout.txt"));
}

TEST_F(Cli, ClosedMeshErrorsNameTheFileAndLeaveNoOutput) {
  write_mesh(dir_ / "s.off", make_random_closed(300, 3, ClosedShape::sphere));
  write_mesh(dir_ / "t.off", make_random_closed(300, 4, ClosedShape::blobby));
  TriangleMesh inside_out = make_random_closed(300, 5, ClosedShape::sphere);
  for (Face& f : inside_out.faces) std::swap(f[1], f[2]);
  write_mesh(dir_ / "inside_out.off", inside_out);
  {
    // 1-3 pairs seed the automatic stage; two that send one place to two far-apart ones
    // contradict each other.
    const TriangleMesh sm = read_mesh(dir_ / "s.off"), tm = read_mesh(dir_ / "t.off");
    const int a = sm.faces[0][0], b = sm.faces[0][1];
    int far = 0;
    for (int v = 0; v < tm.num_vertices(); ++v)
      if ((tm.positions[v] - tm.positions[0]).norm() > (tm.positions[far] - tm.positions[0]).norm())
        far = v;
    std::ofstream(dir_ / "contradicting.txt") << a << " 0\n" << b << " " << far << "\n";
  }
  std::ofstream(dir_ / "range.txt") << "0 0\n1 1\n2 2\n3 9999\n";
  std::ofstream(dir_ / "twice.txt") << "0 0\n1 1\n2 2\n1 3\n";
  std::ofstream(dir_ / "four.txt") << "0 0\n50 50\n100 100\n150 150\n";
  std::ofstream(dir_ / "bad_layout.txt") << "0 1 2\n";
  std::ofstream(dir_ / "features_range.txt") << "5 5\n7 9999\n";
  std::ofstream(dir_ / "features_on_pair.txt") << "50 51\n";
  const std::string st = p("s.off") + " " + p("t.off");
  const std::vector<ErrorCase> cases = {
      {"morph " + p("s.off") + " " + p("a.obj") + " -o " + p("o1"), "a.obj: is an open mesh"},
      {"morph " + st + " -o " + p("o2") + " --pairs " + p("contradicting.txt"),
       "contradict each other"},
      {"morph " + st + " -o " + p("o3") + " --pairs " + p("range.txt"), "does not exist"},
      {"morph " + st + " -o " + p("o4") + " --pairs " + p("twice.txt"), "two pairs"},
      {"morph " + st + " -o " + p("o5") + " --pairs " + p("four.txt") + " --layout " +
           p("bad_layout.txt"),
       "bad_layout.txt: 1 triangles for 4 features"},
      {"morph " + p("s.off") + " " + p("inside_out.off") + " -o " + p("o6"),
       "inside_out.off: is oriented inside out"},
      {"morph " + st + " -o " + p("o10") + " --features " + p("features_range.txt"),
       "features_range.txt: line 2"},
      {"morph " + st + " -o " + p("o11") + " --pairs " + p("four.txt") + " --features " +
           p("features_on_pair.txt"),
       "features_on_pair.txt: pair 0 (50 51) uses a vertex of the layout pair (50 50)"},
  };
  expect_one_line_errors(cases);
  for (const char* o : {"o1", "o2", "o3", "o4", "o5", "o6", "o10", "o11"})
    EXPECT_FALSE(fs::exists(dir_ / o)) << o;
  std::string out;
  EXPECT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("o7") + " --layout " +
                        p("bad_layout.txt"),
                    out),
            2)
      << out;
  // --features on a disk pair is a usage error (a disk has one patch: give them as --pairs).
  EXPECT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("o12") + " --features " +
                        p("features_on_pair.txt"),
                    out),
            2)
      << out;
  EXPECT_FALSE(fs::exists(dir_ / "o12"));
  EXPECT_EQ(run_cli("morph " + st + " -o " + p("o9") + " --layout " + p("bad_layout.txt"), out), 2)
      << out;
  EXPECT_NE(out.find("--layout needs --pairs"), std::string::npos) << out;
  const fs::path torus = shared_model("torus.obj"), eight = shared_model("eight.off");
  if (!torus.empty() && fs::exists(eight)) {
    EXPECT_EQ(run_cli("morph " + torus.string() + " " + eight.string() + " -o " + p("o8"), out), 1);
    EXPECT_NE(out.find("genus 2"), std::string::npos) << out;
  }
}

TEST_F(Cli, BadUsageExitsTwo) {
  std::string out;
  EXPECT_EQ(run_cli("morph " + p("a.obj"), out), 2) << out;
  EXPECT_EQ(
      run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x") + " --pcf-vs 0:0.5,1:0.2",
              out),
      2)
      << out;
  EXPECT_NE(out.find("monotone"), std::string::npos) << out;
  EXPECT_EQ(
      run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x") + " --frames 0", out), 2)
      << out;
  EXPECT_EQ(
      run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x") + " --pcf wobbly", out), 2)
      << out;
  EXPECT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x") + " --at 1.5", out),
            2)
      << out;
  EXPECT_EQ(run_cli("morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x") +
                        " --at 0.5 --at 0.5000001",
                    out),
            2)
      << out;
  EXPECT_NE(out.find("repeats a time"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

// CLI::Range lets NaN through (every comparison with it is false): each floating-point option
// is checked for a finite value first, and the one-line usage error names the option.
TEST_F(Cli, NonFiniteNumbersAreOneLineUsageErrorsNamingTheOption) {
  const std::string morph = "morph " + p("a.obj") + " " + p("b.off") + " -o " + p("x");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {morph + " --geomorph-window nan", "--geomorph-window"},
      {morph + " --geomorph-window NaN", "--geomorph-window"},
      {morph + " --geomorph-window inf", "--geomorph-window"},
      {morph + " --geomorph-window -nan", "--geomorph-window"},
      {morph + " --at nan", "--at"},
      {morph + " --at 0.5 --at -inf", "--at"},
      {morph + " --pcf-vs 0:nan,1:1", "--pcf-vs"},
      {morph + " --pcf-et 0:0,nan:0.5,1:1", "--pcf-et"},
      {morph + " --pcf-vt 0:0,1:inf", "--pcf-vt"},
      {"extract " + p("none.morph") + " --at nan -o " + p("f.ply"), "--at"},
      {"extract " + p("none.morph") + " --at infinity -o " + p("f.ply"), "--at"},
      {"nearest " + p("a.obj") + " 0 nan 0", "points"},
      {"nearest " + p("a.obj") + " 0 0 inf", "points"},
  };
  for (const auto& [args, option] : cases) {
    std::string out;
    EXPECT_EQ(run_cli(args, out), 2) << args << "\n" << out;
    EXPECT_EQ(out.rfind("metamorph: usage error: " + option + ":", 0), 0) << args << "\n" << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  EXPECT_FALSE(fs::exists(dir_ / "f.ply"));
  std::string out;  // finite values still pass
  EXPECT_EQ(run_cli(morph + " --geomorph-window 0.2 --at 0.5 -q", out), 0) << out;
}

TEST_F(Cli, RefusesAnExistingOutputAndWithForceReplacesItOnlyOnSuccess) {
  fs::create_directories(dir_ / "keep");
  std::ofstream(dir_ / "keep" / "marker") << "x";
  const std::string ab = p("a.obj") + " " + p("b.off");
  std::string out;
  EXPECT_EQ(run_cli("morph " + ab + " -o " + p("keep") + " --frames 2 -q", out), 1);
  EXPECT_EQ(out,
            "metamorph: error: " + p("keep") + ": already exists (pass --force to replace it)\n");
  EXPECT_EQ(
      run_cli("morph " + p("missing.obj") + " " + p("b.off") + " -o " + p("keep") + " --force",
              out),
      1);
  EXPECT_TRUE(fs::exists(dir_ / "keep" / "marker"))
      << "a failed run must not touch the existing output";
  EXPECT_EQ(run_cli("morph " + ab + " -o " + p("keep") + " --frames 2 -q --force", out), 0) << out;
  EXPECT_FALSE(fs::exists(dir_ / "keep" / "marker"));
  EXPECT_TRUE(fs::exists(dir_ / "keep" / "stats.json"));

  // The file outputs follow the same rule.
  ASSERT_EQ(run_cli("extract " + p("keep/morph.morph") + " --at 0.5 -o " + p("half.ply"), out), 0)
      << out;
  EXPECT_EQ(run_cli("extract " + p("keep/morph.morph") + " --at 0.5 -o " + p("half.ply"), out), 1);
  EXPECT_EQ(out, "metamorph: error: " + p("half.ply") +
                     ": already exists (pass --force to replace it)\n");
  EXPECT_EQ(
      run_cli("extract " + p("keep/morph.morph") + " --at 0.25 -o " + p("half.ply") + " --force",
              out),
      0)
      << out;
  EXPECT_EQ(run_cli("generate " + p("a.obj"), out), 1);
  EXPECT_EQ(
      run_cli("morph " + ab + " -o " + p("other") + " --morph-file " + p("half.ply") + " -q", out),
      1);
  EXPECT_FALSE(fs::exists(dir_ / "other"));
}

}  // namespace
}  // namespace metamorph::testing
