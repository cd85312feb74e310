// `metamorph generate OUT`: a random disk or closed shape (mesh/generate.h, of genus g:
// mesh/generate_genus.h), for experiments without data.

#include <cstdint>
#include <memory>

#include "core/errors.h"
#include "core/output_files.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "mesh/generate_genus.h"
#include "mesh/punch_holes.h"
#include "subcommand.h"

namespace metamorph {
namespace {

struct GenerateArgs {
  std::string output, shape = "disk";
  int vertices = 1000, holes = 0, genus = 0;
  std::uint64_t seed = 1;
  bool force = false;
};

ClosedShape closed_shape(const std::string& name) {
  return name == "sphere"      ? ClosedShape::sphere
         : name == "ellipsoid" ? ClosedShape::ellipsoid
         : name == "spiky"     ? ClosedShape::spiky
                               : ClosedShape::blobby;
}

int run_generate(const GenerateArgs& a) {
  if (a.holes > 0 && a.shape == "disk")
    throw UsageError(
        "--holes is for the closed shapes (sphere, ellipsoid, blobby, spiky, torus, double-torus, "
        "genus)");
  const bool handles = a.shape == "torus" || a.shape == "double-torus" || a.shape == "genus";
  if (a.shape == "genus" && a.genus == 0) throw UsageError("--shape genus needs --genus G");
  if (a.genus > 0 && a.shape != "genus")
    throw UsageError("--genus is for --shape genus (torus is genus 1, double-torus genus 2)");
  check_output_path(a.output, OutputKind::file, a.force);
  if (handles) {
    const int genus = a.shape == "torus" ? 1 : a.shape == "double-torus" ? 2 : a.genus;
    TriangleMesh mesh = make_random_genus({.genus = genus, .vertices = a.vertices}, a.seed);
    if (a.holes > 0) mesh = punch_holes(mesh, a.holes, a.seed);
    write_mesh_atomically(a.output, mesh);
    return 0;
  }
  TriangleMesh mesh = a.shape == "disk"
                          ? make_random_disk(a.vertices, a.seed)
                          : make_random_closed(a.vertices, a.seed, closed_shape(a.shape));
  if (a.holes > 0) mesh = punch_holes(mesh, a.holes, a.seed);
  write_mesh_atomically(a.output, mesh);
  return 0;
}

}  // namespace

Subcommand add_generate_command(CLI::App& app) {
  auto a = std::make_shared<GenerateArgs>();
  CLI::App* generate =
      app.add_subcommand("generate", "Write a random mesh (for experiments without data)");
  generate->add_option("output", a->output, "Mesh file to write (.obj, .off or .ply)")->required();
  generate->add_flag("--force", a->force, force_help);
  generate->add_option("--vertices", a->vertices, "Approximate vertex count")
      ->check(CLI::Range(16, 10000000));
  generate->add_option("--seed", a->seed, "Random seed");
  generate
      ->add_option("--shape", a->shape,
                   "disk (open), a closed genus-0 sphere, ellipsoid, blobby or spiky shape, or a "
                   "closed torus, double-torus or genus (--genus G) shape: a slab with holes")
      ->check(CLI::IsMember(
          {"disk", "sphere", "ellipsoid", "blobby", "spiky", "torus", "double-torus", "genus"}))
      ->default_val("disk");
  generate
      ->add_option("--holes", a->holes,
                   "Punch this many holes at random places into a closed shape (open, of the "
                   "shape's genus, that many boundary loops)")
      ->check(CLI::Range(0, 20));
  generate->add_option("--genus", a->genus, "Holes of --shape genus (closed, genus G)")
      ->check(CLI::Range(1, 32));
  return {generate, [a] { return run_generate(*a); }};
}

}  // namespace metamorph
