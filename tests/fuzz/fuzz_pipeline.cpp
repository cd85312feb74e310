// The whole `metamorph morph` job on small generated meshes (disks, some with ears or strips,
// spheres with holes, or closed of genus 0 to 3, some of genus 1 to 3 with holes, 30 to 400
// vertices, stretched up to 1000:1) with random pairs, random priority curves and random options,
// validating after every operation. Bad pairs and curves must be refused with one line; every morph
// that runs must start exactly at the source and end exactly at the target.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "fuzz_harness.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "mesh/generate_genus.h"
#include "mesh/punch_holes.h"
#include "open_meshes.h"
#include "pipeline/morph_job.h"
#include "priority/priority_control.h"

namespace {
using namespace metamorph;

/// An open mesh as it comes: a disk, plain, with ears glued on its boundary, or a triangle
/// strip (chords only), so dividing edges and pockets (docs/open-meshes.md) are fuzzed too; or
/// a sphere with 2-4 holes (several loops; a disk when the holes merge as they are punched).
TriangleMesh random_open(FuzzedDataProvider& in, int vertices, std::uint32_t seed) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 3:
      try {
        return punch_holes(make_random_closed(vertices, seed, ClosedShape::sphere),
                           in.ConsumeIntegralInRange(2, 4), seed);
      } catch (const InputError&) {
        return make_random_disk(vertices, seed);
      }
    case 1:
      return testing::with_boundary_ears(make_random_disk(vertices, seed),
                                         in.ConsumeIntegralInRange(1, 12));
    case 2:
      return testing::triangle_strip(std::max(2, vertices / 2));
    default:
      return make_random_disk(vertices, seed);
  }
}

TriangleMesh random_mesh(FuzzedDataProvider& in, bool closed, int genus, int holes) {
  const int vertices = in.ConsumeIntegralInRange(30, 400);
  const auto seed = in.ConsumeIntegral<std::uint32_t>();
  TriangleMesh mesh =
      genus > 0 ? make_random_genus({.genus = genus, .vertices = std::max(vertices, 100)}, seed)
      : closed
          ? make_random_closed(vertices, seed,
                               in.PickValueInArray({ClosedShape::sphere, ClosedShape::ellipsoid,
                                                    ClosedShape::blobby}))
          : random_open(in, vertices, seed);
  // Handles with holes (open genus g); where the holes cannot be punched, closed.
  if (genus > 0 && holes > 0) try {
      mesh = punch_holes(mesh, holes, seed);
    } catch (const InputError&) {
    }
  // Extreme aspect ratios: one axis scaled by 10^k, k in [-3, 3].
  const double stretch = std::pow(10.0, in.ConsumeIntegralInRange(-3, 3));
  const int axis = in.ConsumeIntegralInRange(0, 2);
  for (Vec3& p : mesh.positions) p[axis] *= stretch;
  return mesh;
}

/// A curve as the user would type it: mostly well-formed, sometimes not.
std::string random_curve(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return in.ConsumeRandomLengthString(40);
  std::ostringstream text;
  const int points = in.ConsumeIntegralInRange(2, 6);
  double y = 0;
  for (int i = 0; i < points; ++i) {
    const double x = i == points - 1 ? 1.0 : static_cast<double>(i) / (points - 1);
    y = std::min(1.0, y + in.ConsumeProbability<double>() / 2);
    text << (i ? "," : "") << x << ':' << (i == points - 1 ? 1.0 : y);
  }
  return text.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const std::filesystem::path folder = fuzz::scratch_folder();
  const bool closed = in.ConsumeBool();
  // A quarter of the closed pairs have handles: genus 1 to 3 (issue 17), a third of those with
  // one or two holes in both meshes.
  const int genus =
      closed && in.ConsumeIntegralInRange(0, 3) == 0 ? in.ConsumeIntegralInRange(1, 3) : 0;
  const int holes =
      genus > 0 && in.ConsumeIntegralInRange(0, 2) == 0 ? in.ConsumeIntegralInRange(1, 2) : 0;
  const TriangleMesh source = random_mesh(in, closed, genus, holes),
                     target = random_mesh(in, closed, genus, holes);
  write_mesh(folder / "source.ply", source);
  write_mesh(folder / "target.ply", target);

  MorphJob job;
  job.source = folder / "source.ply";
  job.target = folder / "target.ply";
  job.output = folder / "out";
  job.force = true;
  job.threads = 1;  // the fuzzer runs one input at a time; threads are tested elsewhere
  job.frames = in.ConsumeIntegralInRange(1, 4);
  job.check_level = CheckLevel::local;
  job.geomorph = in.ConsumeBool();
  job.geomorph_window = in.ConsumeProbability<double>();
  job.second_pass = in.ConsumeBool();
  job.interpolation = in.PickValueInArray({Interpolation::automatic, Interpolation::linear,
                                           Interpolation::normalized, Interpolation::rigid});
  const auto presets = priority_control_presets();
  job.preset = presets[in.ConsumeIntegralInRange<std::size_t>(0, presets.size() - 1)];
  if (in.ConsumeBool()) {
    std::ofstream pairs(folder / "pairs.txt", std::ios::trunc);
    const int count = in.ConsumeIntegralInRange(0, 8);
    for (int i = 0; i < count; ++i)
      pairs << in.ConsumeIntegralInRange(0, source.num_vertices() - 1) << ' '
            << in.ConsumeIntegralInRange(0, target.num_vertices() - 1) << '\n';
    job.pairs = folder / "pairs.txt";
  }
  fuzz::expect_clean_failure_or_success([&] {
    job.control = priority_control_preset(job.preset);
    if (in.ConsumeBool()) job.control.source_vertices = PriorityCurve::parse(random_curve(in));
    if (in.ConsumeBool()) job.control.target_vertices = PriorityCurve::parse(random_curve(in));
    if (in.ConsumeBool()) job.control.source_edges = PriorityCurve::parse(random_curve(in));
    if (in.ConsumeBool()) job.control.target_edges = PriorityCurve::parse(random_curve(in));
    run_morph_job(job);
    // The end frames are exactly the inputs (as written and read back).
    const TriangleMesh first = read_mesh(job.output / frame_file_name(job, 0, 0.0));
    const TriangleMesh last = read_mesh(job.output / frame_file_name(job, job.frames, 1.0));
    if (first.positions != read_mesh(job.source).positions ||
        first.faces != read_mesh(job.source).faces ||
        last.positions != read_mesh(job.target).positions ||
        last.faces != read_mesh(job.target).faces) {
      std::fprintf(stderr, "finding: an end frame differs from its input\n");
      std::abort();
    }
  });
  return 0;
}
