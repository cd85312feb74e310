// Stress and soak: many random pairs, closed and open, 50 to METAMORPH_SOAK_MAX_VERTICES vertices
// (log-uniform), some stretched up to 1000:1 along one axis, some with near-degenerate (but
// valid) triangles, some with long thin spikes; a fifth of the disks have ears glued on their
// boundary and a fifth are triangle strips (every vertex on the boundary, chords only). Each must
// morph with automatic features, be checked fold-over free (exact) after every operation, have
// exact end frames, and keep every frame a clean manifold within the vertex bounds.
//
// The suite runs METAMORPH_SOAK_PAIRS pairs (default 100, up to 3,000 vertices); a soak is the
// same test with more, e.g.
//   METAMORPH_SOAK_PAIRS=2000 METAMORPH_SOAK_MAX_VERTICES=20000 METAMORPH_SOAK_SEED=7
//   build/tests/test_soak
// (docs/reliability.md has the runs so far).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>
#include <span>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "loops_run.h"
#include "mesh/generate.h"
#include "mesh/punch_holes.h"
#include "open_meshes.h"
#include "support.h"

namespace metamorph::testing {
namespace {

Vec3 face_normal(const TriangleMesh& m, const Face& f) {
  return (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
}

/// Moves about `fraction` of the vertices 99.9 % of the way towards the middle of the opposite
/// edge of one of their triangles, which becomes a needle of a thousandth of its area; a move
/// is kept only if no triangle around the vertex turns over (its normal stays within 90 degrees).
int make_slivers(TriangleMesh& mesh, std::mt19937_64& rng, double fraction) {
  const VertexFaces around = vertex_faces(mesh);
  std::uniform_real_distribution<double> unit(0, 1);
  int moved = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (unit(rng) >= fraction) continue;
    const std::span<const int> faces(around.faces.data() + around.offsets[v],
                                     around.offsets[v + 1] - around.offsets[v]);
    if (faces.empty()) continue;
    const Face& f = mesh.faces[faces[rng() % faces.size()]];
    int a = -1, b = -1;
    for (int i = 0; i < 3; ++i)
      if (f[i] == v) a = f[(i + 1) % 3], b = f[(i + 2) % 3];
    const Vec3 old = mesh.positions[v];
    std::vector<Vec3> normals;
    for (int g : faces) normals.push_back(face_normal(mesh, mesh.faces[g]));
    mesh.positions[v] = old + 0.999 * (0.5 * (mesh.positions[a] + mesh.positions[b]) - old);
    bool kept = true;
    for (std::size_t k = 0; k < faces.size() && kept; ++k)
      kept = face_normal(mesh, mesh.faces[faces[k]]).dot(normals[k]) > 0;
    if (kept)
      ++moved;
    else
      mesh.positions[v] = old;
  }
  return moved;
}

struct SoakMesh {
  TriangleMesh mesh;
  std::string description;
};

SoakMesh random_soak_mesh(std::mt19937_64& rng, bool closed, int max_vertices) {
  std::uniform_real_distribution<double> unit(0, 1);
  const int vertices =
      static_cast<int>(std::round(50.0 * std::pow(max_vertices / 50.0, unit(rng))));
  const std::uint64_t seed = rng();
  SoakMesh out;
  std::ostringstream description;
  if (closed) {
    const ClosedShape shapes[] = {ClosedShape::sphere, ClosedShape::ellipsoid, ClosedShape::blobby,
                                  ClosedShape::spiky};
    const char* names[] = {"sphere", "ellipsoid", "blobby", "spiky"};
    const int s = static_cast<int>(rng() % 4);
    out.mesh = make_random_closed(vertices, seed, shapes[s]);
    description << names[s];
  } else {
    // Boundaries a straight-sided domain cannot take as they are (issue 16), chosen from the
    // seed so that the random sequence of earlier soaks stays the same.
    if (seed % 5 == 0) {
      out.mesh = with_boundary_ears(make_random_disk(vertices, seed), 2 + vertices / 100);
      description << "eared disk";
    } else if (seed % 5 == 1) {
      out.mesh = triangle_strip(std::max(4, vertices / 2));
      description << "strip";
    } else {
      out.mesh = make_random_disk(vertices, seed);
      description << "disk";
    }
  }
  description << ' ' << out.mesh.num_vertices() << "v seed " << seed;
  if (unit(rng) < 0.3) {  // an extreme aspect ratio
    int k = static_cast<int>(rng() % 6) - 3;
    if (k >= 0) ++k;  // 10^-3 .. 10^3, never 1
    const int axis = static_cast<int>(rng() % 3);
    for (Vec3& p : out.mesh.positions) p[axis] *= std::pow(10.0, k);
    description << " stretched 1e" << k << " along "
                << "xyz"[axis];
  }
  if (unit(rng) < 0.3) description << " slivers " << make_slivers(out.mesh, rng, 0.05);
  out.description = description.str();
  return out;
}

TEST(Soak, RandomPairsMorphFoldOverFreeWithExactEnds) {
  const int pairs = static_cast<int>(env_or("METAMORPH_SOAK_PAIRS", 100));
  const int max_vertices = static_cast<int>(env_or("METAMORPH_SOAK_MAX_VERTICES", 3000));
  const auto seed = static_cast<std::uint64_t>(env_or("METAMORPH_SOAK_SEED", 1));
  // Pairs before this one are generated (the random sequence is the same) but not morphed: to
  // rerun one pair of a long soak.
  const int first = static_cast<int>(env_or("METAMORPH_SOAK_FIRST", 0));
  std::mt19937_64 rng(seed);
  const auto& presets = priority_control_presets();
  int closed_pairs = 0, disk_pairs = 0;
  long long largest = 0;
  double slowest = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < pairs && !HasFailure(); ++i) {
    const bool closed = rng() % 2 == 0;
    SoakMesh s = random_soak_mesh(rng, closed, max_vertices);
    SoakMesh t = random_soak_mesh(rng, closed, max_vertices);
    const std::string& preset = presets[rng() % presets.size()];
    if (i < first) continue;
    SCOPED_TRACE("pair " + std::to_string(i) + " (seed " + std::to_string(seed) +
                 "): " + s.description + " -> " + t.description + ", " + preset);
    largest = std::max<long long>(largest, s.mesh.num_vertices() + t.mesh.num_vertices());
    const auto pair_start = std::chrono::steady_clock::now();
    try {
      // CheckLevel::local: after every operation the triangulation around it is checked
      // (exact orientation of every new triangle, adjacency, one fan per vertex).
      if (closed) {
        const ClosedRun run = run_closed_pipeline(
            make_input_mesh(s.mesh, "source"), make_input_mesh(t.mesh, "target"), std::nullopt,
            priority_control_preset(preset), CheckLevel::local, Interpolation::automatic, 1);
        expect_closed_morph_invariants(run, 4);
        ++closed_pairs;
      } else {
        const PipelineRun run = run_pipeline(
            make_input_mesh(s.mesh, "source"), make_input_mesh(t.mesh, "target"), std::nullopt,
            priority_control_preset(preset), CheckLevel::local, Interpolation::automatic);
        expect_morph_invariants(run, 4);
        ++disk_pairs;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw: " << e.what();
    }
    slowest = std::max(
        slowest,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - pair_start).count());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "soak: %d pairs (%d closed, %d disks), seed %llu, up to %d vertices per mesh, "
      "largest pair %lld vertices, %.1f s (slowest pair %.2f s)\n",
      closed_pairs + disk_pairs, closed_pairs, disk_pairs, static_cast<unsigned long long>(seed),
      max_vertices, largest, seconds, slowest);
  RecordProperty("pairs", closed_pairs + disk_pairs);
}

}  // namespace
}  // namespace metamorph::testing

namespace metamorph::testing {
namespace {

TEST(Soak, RandomHoledPairsKeepEveryLoop) {
  // Genus-0 surfaces with 2-5 holes punched at random places (issue 16 part 2): every frame
  // keeps every loop (loops_run.h), the end frames are exact.
  const int pairs = static_cast<int>(env_or("METAMORPH_SOAK_HOLED_PAIRS", 6));
  const auto seed = static_cast<std::uint64_t>(env_or("METAMORPH_SOAK_SEED", 1));
  std::mt19937_64 rng(seed + 16);
  const ClosedShape shapes[] = {ClosedShape::sphere, ClosedShape::ellipsoid, ClosedShape::blobby};
  const auto& presets = priority_control_presets();
  for (int i = 0; i < pairs && !HasFailure(); ++i) {
    const int holes = 2 + static_cast<int>(rng() % 4);
    const int ns = 300 + static_cast<int>(rng() % 1200), nt = 300 + static_cast<int>(rng() % 1200);
    const std::uint64_t ss = rng(), st = rng();
    const ClosedShape a = shapes[rng() % 3], b = shapes[rng() % 3];
    const std::string& preset = presets[rng() % presets.size()];
    SCOPED_TRACE("holed pair " + std::to_string(i) + ": " + std::to_string(holes) + " holes, " +
                 std::to_string(ns) + "v seed " + std::to_string(ss) + " -> " + std::to_string(nt) +
                 "v seed " + std::to_string(st) + ", " + preset);
    // Holes can merge when they are punched (punch_holes says so): the next seed then.
    auto holed = [holes](int n, std::uint64_t from, ClosedShape shape) {
      for (std::uint64_t k = 0;; ++k) try {
          return punch_holes(make_random_closed(n, from + k, shape), holes, from + k);
        } catch (const InputError&) {
          if (k == 20) throw;
        }
    };
    const TriangleMesh source = holed(ns, ss, a), target = holed(nt, st, b);
    try {
      const LoopsRun run =
          run_loops(source, target, std::nullopt, preset, Interpolation::automatic, 1);
      expect_loops_kept(run, 40);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw: " << e.what();
    }
  }
}

}  // namespace
}  // namespace metamorph::testing
