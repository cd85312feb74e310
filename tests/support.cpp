#include "support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "core/errors.h"
#include "pipeline/closed_preparation.h"

namespace metamorph::testing {

std::filesystem::path shared_model(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(METAMORPH_SHARED_MODELS) / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

std::filesystem::path shared_tool(const std::string& name) {
  const char* dir = std::getenv("METAMORPH_SHARED_TOOLS");
  const std::filesystem::path p =
      (dir ? std::filesystem::path(dir)
           : std::filesystem::path(METAMORPH_SHARED_MODELS).parent_path() / "tools") /
      name;
  return std::filesystem::exists(p) && std::filesystem::exists("/usr/bin/python3")
             ? p
             : std::filesystem::path();
}

PipelineRun run_pipeline(InputMesh source, InputMesh target,
                         const std::optional<std::vector<VertexPair>>& pairs,
                         const PriorityControl& control, CheckLevel check,
                         Interpolation interpolation) {
  PipelineRun run{std::move(source), std::move(target), {}, {}};
  run.pair = embed_disk_pair(run.source, run.target, pairs);
  const PatchPair& patch = run.patch();
  EXPECT_EQ(first_folded_face(patch.source_mesh.faces, patch.source_embedding.positions), -1);
  EXPECT_EQ(first_folded_face(patch.target_mesh.faces, patch.target_embedding.positions), -1);
  match_patches(run.pair);
  EXPECT_EQ(first_folded_face(patch.source_mesh.faces, run.matching().snapped_source), -1);
  run.morph = make_surface_morph(run.pair, control, interpolation);
  EXPECT_TRUE(is_single_disk(run.morph));
  // 3D positions consistent: every morph vertex carries its input positions exactly, and a vertex
  // present in one mesh only gets a point of the other surface inside its bounding box.
  const TriangleMesh &sm = run.pair.source.mesh, &tm = run.pair.target.mesh;  // refined
  Eigen::AlignedBox3d box_s(sm.positions[0]), box_t(tm.positions[0]);
  for (const Vec3& p : sm.positions) box_s.extend(p);
  for (const Vec3& p : tm.positions) box_t.extend(p);
  // Rounding: a point interpolated on a flat boundary face may lie a few ulps outside.
  for (Eigen::AlignedBox3d* box : {&box_s, &box_t}) {
    const Vec3 slack = Vec3::Constant(1e-12 * box->diagonal().norm());
    box->extend(box->min() - slack);
    box->extend(box->max() + slack);
  }
  for (const MorphVertex& v : run.problem().vertices) {
    if (v.source_index >= 0)
      EXPECT_EQ(v.source, sm.positions[v.source_index]);
    else
      EXPECT_TRUE(box_s.contains(v.source));
    if (v.target_index >= 0)
      EXPECT_EQ(v.target, tm.positions[v.target_index]);
    else
      EXPECT_TRUE(box_t.contains(v.target))
          << v.target.transpose() << " not in " << box_t.min().transpose() << " .. "
          << box_t.max().transpose();
  }
  build_surface_transformation(run.morph, {check});
  return run;
}

bool identical(const TriangleMesh& a, const TriangleMesh& b) { return same_mesh(a, b); }

namespace {

/// The invariants of any N-frame run, whichever builder makes the frames: counts in
/// [min_vertices, max_vertices], every frame a clean genus-0 manifold with `loops` boundary
/// loops, exact ends (frame 0 in the source's own face order), frame i of N == frame 2i of 2N.
void expect_frame_sequence(const std::function<Frame(double)>& coarse,
                           const std::function<Frame(double)>& fine, int frames,
                           const TriangleMesh& source, const TriangleMesh& target, int min_vertices,
                           int max_vertices, std::size_t loops, int genus = 0) {
  for (int i = 0; i <= frames; ++i) {
    const double t = i == frames ? 1.0 : static_cast<double>(i) / frames;
    const Frame f = coarse(t);
    const int nv = f.mesh.num_vertices();
    EXPECT_GE(nv, min_vertices) << "t=" << t;
    EXPECT_LE(nv, max_vertices) << "t=" << t;
    MeshTopology topo;
    EXPECT_NO_THROW(topo = validate_mesh(f.mesh, "frame")) << "t=" << t;
    EXPECT_EQ(topo.boundary_loops.size(), loops) << "t=" << t;
    EXPECT_EQ(topo.genus, genus) << "t=" << t;
    EXPECT_EQ(topo.euler_characteristic, 2 - 2 * genus - static_cast<int>(loops)) << "t=" << t;
    if (i == 0) {
      EXPECT_TRUE(identical(f.mesh, source)) << "frame 0 differs from the source";
      EXPECT_EQ(f.mesh.faces, source.faces) << "frame 0 should keep the source face order";
    }
    if (i == frames) {
      EXPECT_TRUE(identical(f.mesh, target)) << "last frame differs from the target";
    }
    const double t2 = 2 * i == 2 * frames ? 1.0 : static_cast<double>(2 * i) / (2 * frames);
    EXPECT_TRUE(identical(f.mesh, fine(t2).mesh))
        << "frame " << i << " of " << frames << " != frame " << 2 * i << " of " << 2 * frames;
  }
}

}  // namespace

void expect_morph_invariants(const PipelineRun& run, int frames, const Geomorph* geomorph) {
  // As the morph job runs a disk: one patch whose end frames are the input files, while the
  // problem holds the refined meshes (Steiner vertices at dividing edges). The upper bound
  // counts the Steiner vertices, the lower bound is the inputs' min(m, n).
  const int m = run.pair.source.mesh.num_vertices(), n = run.pair.target.mesh.num_vertices();
  const SurfaceMorph& morph = run.morph;
  SurfaceGeomorph glides;
  if (geomorph) glides.patches.push_back(*geomorph);
  const FrameOptions options{.geomorph = geomorph ? &glides : nullptr};
  SurfaceFrameBuilder coarse(morph, options), fine(morph, options);
  expect_frame_sequence([&](double t) { return coarse.frame_at(t); },
                        [&](double t) { return fine.frame_at(t); }, frames, run.source.mesh,
                        run.target.mesh,
                        std::min(run.source.mesh.num_vertices(), run.target.mesh.num_vertices()),
                        m + n - run.problem().matched_vertices, 1);
}

InputMesh closed(int n, std::uint64_t seed, ClosedShape shape, const std::string& name) {
  return make_input_mesh(make_random_closed(n, seed, shape), name);
}

ClosedRun run_closed_pipeline(InputMesh source, InputMesh target,
                              const std::optional<std::vector<VertexPair>>& pairs,
                              const PriorityControl& control, CheckLevel check,
                              Interpolation interpolation, int threads) {
  return run_closed_pipeline(std::move(source), std::move(target),
                             {.pairs = pairs, .threads = threads}, control, check, interpolation);
}

ClosedRun run_closed_pipeline(InputMesh source, InputMesh target,
                              const ClosedLayoutOptions& options, const PriorityControl& control,
                              CheckLevel check, Interpolation interpolation) {
  ClosedRun run{std::move(source), std::move(target), {}, {}};
  run.pair = prepare_closed_pair(run.source, run.target, options);
  const PatchLayout& layout = run.pair.layout;
  EXPECT_EQ(layout.patches.size(), 2 * layout.features.size() - 4);
  EXPECT_EQ(layout.edges.size(), 3 * layout.features.size() - 6);
  for (const PatchPair& p : run.pair.patches) {
    EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.source_embedding.positions), -1);
    EXPECT_EQ(first_folded_face(p.target_mesh.faces, p.target_embedding.positions), -1);
    EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.matching.snapped_source), -1);
  }
  run.morph = make_surface_morph(run.pair, control, interpolation);
  build_surface_transformation(run.morph, {check}, options.threads);
  return run;
}

void expect_closed_morph_invariants(const ClosedRun& run, int frames, const FrameOptions& options) {
  // The upper bound counts Steiner vertices (m, n of the refined meshes); the lower bound is
  // the inputs' min(m, n).
  const int m = run.pair.source.mesh.num_vertices(), n = run.pair.target.mesh.num_vertices();
  SurfaceFrameBuilder coarse(run.morph, options), fine(run.morph, options);
  expect_frame_sequence([&](double t) { return coarse.frame_at(t); },
                        [&](double t) { return fine.frame_at(t); }, frames, run.source.mesh,
                        run.target.mesh,
                        std::min(run.source.mesh.num_vertices(), run.target.mesh.num_vertices()),
                        m + n - run.morph.matched_vertices,
                        run.source.topology.boundary_loops.size(), run.source.topology.genus);
}

void expect_closed_after_every_operation(const ClosedRun& run, std::size_t limit) {
  // Before the first operation the glued patches are the (refined) source, face for face.
  {
    SurfaceFrameBuilder start(run.morph, {.second_pass = false});
    const Frame f = start.frame_at(kEarliestStamp / 2);
    EXPECT_EQ(f.mesh.positions.size(), run.pair.source.mesh.positions.size());
    EXPECT_TRUE(same_faces(f.mesh.faces, run.pair.source.mesh.faces));
  }
  std::vector<double> stamps;
  for (const PatchMorph& p : run.morph.patches)
    for (std::size_t i = 0; i < p.transformation.log.size(); ++i)
      stamps.push_back(p.transformation.log.entry(i).time);
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  if (limit > 0 && stamps.size() > limit) {
    std::vector<double> some;
    for (std::size_t i = 0; i < limit; ++i) some.push_back(stamps[i * stamps.size() / limit]);
    stamps = std::move(some);
  }
  SurfaceFrameBuilder frames(run.morph, {.second_pass = false});
  int failures = 0;
  for (double t : stamps) {
    if (t >= 1.0) continue;  // t = 1 is the unrefined target, checked elsewhere
    const Frame f = frames.frame_at(t);
    try {
      const MeshTopology topo = validate_mesh(f.mesh, "frame");
      const std::size_t loops = run.source.topology.boundary_loops.size();
      if (topo.boundary_loops.size() != loops ||
          topo.euler_characteristic != 2 - 2 * run.source.topology.genus - static_cast<int>(loops))
        ++failures;
    } catch (const InputError& e) {
      if (++failures < 4) ADD_FAILURE() << "after the operations at t=" << t << ": " << e.what();
    }
  }
  EXPECT_EQ(failures, 0) << "of " << stamps.size() << " operation times";
}

ScratchFolder::ScratchFolder(const std::string& prefix) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  path_ = std::filesystem::temp_directory_path() /
          (prefix + "_" + (test ? std::string(test->name()) : "none") + "_" +
           std::to_string(::getpid()));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {

int run_command(const std::string& command, std::string& output);

}  // namespace

int run_python(const std::filesystem::path& script, const std::vector<std::filesystem::path>& args,
               std::string& output) {
  auto quoted = [](const std::filesystem::path& p) {
    std::string out = "'";
    for (char c : p.string()) {
      if (c == '\'')
        out += "'\\''";
      else
        out += c;
    }
    out += '\'';
    return out;
  };
  std::string command = "/usr/bin/python3 " + quoted(script);
  for (const auto& a : args) command.append(1, ' ').append(quoted(a));
  return run_command(command.append(" 2>&1"), output);
}

int run_cli(const std::string& arguments, std::string& output) {
  return run_command(std::string(METAMORPH_CLI) + " " + arguments + " 2>&1", output);
}

namespace {

int run_command(const std::string& command, std::string& output) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  output.clear();
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

long long env_or(const char* name, long long fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::atoll(value) : fallback;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

}  // namespace metamorph::testing
