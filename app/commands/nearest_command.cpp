// `metamorph nearest MESH x y z ...`: the vertex nearest to each point (to write --pairs files
// by hand).

#include <iostream>
#include <memory>

#include "core/errors.h"
#include "io/mesh_io.h"
#include "pipeline/input_mesh.h"
#include "subcommand.h"

namespace metamorph {
namespace {

struct NearestArgs {
  std::string mesh;
  std::vector<double> points;
};

int run_nearest(const NearestArgs& a) {
  if (a.points.size() % 3 != 0) throw UsageError("points come as x y z triples");
  const InputMesh in = load_input_mesh(a.mesh);
  for (std::size_t i = 0; i < a.points.size(); i += 3) {
    const Vec3 q(a.points[i], a.points[i + 1], a.points[i + 2]);
    int best = 0;
    for (int v = 1; v < in.mesh.num_vertices(); ++v)
      if ((in.mesh.positions[v] - q).squaredNorm() < (in.mesh.positions[best] - q).squaredNorm())
        best = v;
    const Vec3& p = in.mesh.positions[best];
    std::cout << best << "  # at " << format_double(p.x()) << ' ' << format_double(p.y()) << ' '
              << format_double(p.z()) << ", " << format_double((p - q).norm())
              << " from the point\n";
  }
  return 0;
}

}  // namespace

Subcommand add_nearest_command(CLI::App& app) {
  auto a = std::make_shared<NearestArgs>();
  CLI::App* nearest = app.add_subcommand(
      "nearest",
      "List the vertices of MESH nearest to given points (to write --pairs files by hand)");
  nearest->add_option("mesh", a->mesh, "Mesh file")->required();
  nearest->add_option("points", a->points, "x y z [x y z ...]")->required()->check(finite_number);
  return {nearest, [a] { return run_nearest(*a); }};
}

}  // namespace metamorph
