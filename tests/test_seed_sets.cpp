// Seed sets of 2-3 pairs (`--pairs` with fewer than four): right seeds are accepted and kept by
// the dense map, mirrored ones (left paired with right) are refused naming the pairs. On a shape
// made mirror symmetric by construction (left and right known) and on the shared cow -> horse.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/errors.h"
#include "correspondence/correspondence.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "support.h"

namespace metamorph {
namespace {

double seed_diagonal(const TriangleMesh& m) {
  Vec3 lo = m.positions[0], hi = lo;
  for (const Vec3& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

/// A star-shaped "animal" symmetric about the plane x = 0 by construction: the unit sphere
/// (random points, their hull: irregular connectivity, different per `seed`) pushed out by
/// protrusions at a nose and a tail on the plane and two legs on each side, the right ones the
/// left ones mirrored. `legs` scales the legs' length (a differently proportioned animal).
struct SymmetricAnimal {
  TriangleMesh mesh;
  int nose = 0, tail = 0, left_front = 0, right_front = 0, left_back = 0, right_back = 0;
};

SymmetricAnimal symmetric_animal(int vertices, std::uint64_t seed, double legs) {
  SymmetricAnimal a{make_random_closed(vertices, seed, ClosedShape::sphere)};
  const Vec3 nose = Vec3(0, 0.3, 1).normalized(), tail = Vec3(0, 0.1, -1).normalized();
  const Vec3 front = Vec3(0.5, -0.8, 0.45).normalized(), back = Vec3(0.5, -0.8, -0.45).normalized();
  auto mirrored = [](Vec3 d) { return Vec3(-d.x(), d.y(), d.z()); };
  const std::vector<std::pair<Vec3, double>> bumps = {{nose, 0.8},
                                                      {tail, 0.5},
                                                      {front, 0.9 * legs},
                                                      {back, 0.7 * legs},
                                                      {mirrored(front), 0.9 * legs},
                                                      {mirrored(back), 0.7 * legs}};
  for (Vec3& p : a.mesh.positions) {
    const Vec3 d = p.normalized();
    double r = 1.0;
    for (const auto& [c, height] : bumps) r += height * std::exp(-(1.0 - d.dot(c)) / 0.04);
    p = r * d;
  }
  auto nearest = [&](const Vec3& d) {
    int best = 0;
    for (int v = 0; v < a.mesh.num_vertices(); ++v)
      if (a.mesh.positions[v].normalized().dot(d) > a.mesh.positions[best].normalized().dot(d))
        best = v;
    return best;
  };
  a.nose = nearest(nose), a.tail = nearest(tail);
  a.left_front = nearest(front), a.right_front = nearest(mirrored(front));
  a.left_back = nearest(back), a.right_back = nearest(mirrored(back));
  return a;
}

/// The seeds' error in the dense map: the largest distance of a seed's image from its partner,
/// over the target's diagonal.
double worst_seed(const Correspondence& c, const TriangleMesh& target,
                  const std::vector<VertexPair>& seeds) {
  double worst = 0.0;
  for (const VertexPair& s : seeds)
    worst =
        std::max(worst, (target.positions[c.dense[s.source]] - target.positions[s.target]).norm());
  return worst / seed_diagonal(target);
}

void expect_refused_naming(const TriangleMesh& source, const TriangleMesh& target,
                           const std::vector<VertexPair>& seeds) {
  CorrespondenceOptions options;
  options.seeds = seeds;
  options.seeds_file = "mirrored.pairs";
  try {
    find_correspondence(source, target, options);
    ADD_FAILURE() << "mirrored seeds were accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mirrored.pairs"), std::string::npos) << what;
    EXPECT_NE(what.find("mirrored"), std::string::npos) << what;
    for (std::size_t i = 0; i < seeds.size(); ++i)
      EXPECT_NE(what.find("pair " + std::to_string(i)), std::string::npos) << what;
  }
}

// Left and right known by construction; the target is another mesh of the animal (other
// connectivity) with longer legs. Right seeds, on the plane or on one side, are accepted and
// kept.
TEST(SeedSets, RightSeedsAcceptedOnASymmetricShape) {
  const SymmetricAnimal s = symmetric_animal(2500, 3, 1.0), t = symmetric_animal(2800, 4, 1.4);
  for (const std::vector<VertexPair>& right :
       {std::vector<VertexPair>{{s.nose, t.nose}, {s.tail, t.tail}},
        std::vector<VertexPair>{{s.nose, t.nose}, {s.left_front, t.left_front}},
        std::vector<VertexPair>{
            {s.tail, t.tail}, {s.left_back, t.left_back}, {s.right_front, t.right_front}}}) {
    CorrespondenceOptions options;
    options.seeds = right;
    Correspondence c;
    ASSERT_NO_THROW(c = find_correspondence(s.mesh, t.mesh, options)) << right.size() << " seeds";
    EXPECT_LT(worst_seed(c, t.mesh, right), 0.03);
  }
}

// The same animal with a left leg paired with the right one: refused, naming the pairs (with an
// intermediate rule that took the best of all unseeded candidates, 2 of these 3 were accepted).
TEST(SeedSets, MirroredSeedsRefusedOnASymmetricShape) {
  const SymmetricAnimal s = symmetric_animal(2500, 3, 1.0), t = symmetric_animal(2800, 4, 1.4);
  expect_refused_naming(s.mesh, t.mesh, {{s.nose, t.nose}, {s.left_front, t.right_front}});
  expect_refused_naming(s.mesh, t.mesh,
                        {{s.left_front, t.right_front}, {s.left_back, t.right_back}});
  expect_refused_naming(s.mesh, t.mesh,
                        {{s.nose, t.nose}, {s.tail, t.tail}, {s.right_back, t.left_back}});
}

// cow -> horse with the nose and the tail of examples/cow-horse.pairs: both on the animals'
// mirror plane, so a reflection keeps them as well as the right map, and no candidate keeps
// them (the horse's tail is missed by 0.29 of the diameter): refused as "mirrored" until
// 2026-12-17. Accepted now, flagged unsure naming both, and pulled onto their partners.
TEST(SeedSets, CowHorseNoseAndTailAcceptedAndPulledIn) {
  const auto cow = testing::shared_model("cow.off"), horse = testing::shared_model("horse.off");
  if (cow.empty() || horse.empty()) GTEST_SKIP() << "../shared/models not present";
  const TriangleMesh source = read_mesh(cow), target = read_mesh(horse);
  CorrespondenceOptions options;
  options.seeds = {{1156, 493}, {2334, 178}};
  Correspondence c;
  ASSERT_NO_THROW(c = find_correspondence(source, target, options));
  EXPECT_TRUE(c.unsure);
  EXPECT_NE(c.reason.find("pair 1 (2334 178)"), std::string::npos) << c.reason;
  EXPECT_LT(worst_seed(c, target, options.seeds), 0.03);
}

// The cow's left front hoof paired with the horse's right one (examples/cow-horse.pairs: 771 is
// the cow's front-left foot, 977 the horse's front-right), with the nose, and with nose and tail.
TEST(SeedSets, CowHorseSwappedHoofRefused) {
  const auto cow = testing::shared_model("cow.off"), horse = testing::shared_model("horse.off");
  if (cow.empty() || horse.empty()) GTEST_SKIP() << "../shared/models not present";
  const TriangleMesh source = read_mesh(cow), target = read_mesh(horse);
  expect_refused_naming(source, target, {{1156, 493}, {771, 977}});
  expect_refused_naming(source, target, {{1156, 493}, {2334, 178}, {771, 977}});
}

// pig -> triceratops, the nose with the front-left hoof (examples/pig-triceratops.pairs: 127 ->
// 1239) and with the hoof paired with the right one (1366). The map the surfaces choose tells the
// short front legs apart only weakly (the pig's hoof lands 0.14 of the diameter from the left
// one, 0.22 from the right), the reflected fit 0.10 from the right one: the swapped set is
// refused, the right one accepted.
TEST(SeedSets, PigTriceratopsFrontHoofSwappedRefusedRightAccepted) {
  const auto pig = testing::shared_model("pig.off"), tri = testing::shared_model("triceratops.off");
  if (pig.empty() || tri.empty()) GTEST_SKIP() << "../shared/models not present";
  const TriangleMesh source = read_mesh(pig), target = read_mesh(tri);
  CorrespondenceOptions options;
  options.seeds = {{716, 409}, {127, 1239}};
  EXPECT_NO_THROW(find_correspondence(source, target, options));
  expect_refused_naming(source, target, {{716, 409}, {127, 1366}});
}

}  // namespace
}  // namespace metamorph
