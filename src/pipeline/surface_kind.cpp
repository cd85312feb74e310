#include "pipeline/surface_kind.h"

#include <string>

#include "core/errors.h"

namespace metamorph {
namespace {

std::string describe(const MeshTopology& t) {
  if (t.boundary_loops.empty()) return "a closed mesh of genus " + std::to_string(t.genus);
  return "an open mesh with " + std::to_string(t.boundary_loops.size()) +
         " boundary loop(s) and genus " + std::to_string(t.genus);
}

}  // namespace

SurfaceKind surface_kind(const MeshTopology& topology) {
  if (topology.genus != 0)
    return topology.boundary_loops.empty() ? SurfaceKind::closed_genus : SurfaceKind::open_genus;
  if (topology.boundary_loops.empty()) return SurfaceKind::closed_sphere;
  if (topology.boundary_loops.size() == 1) return SurfaceKind::disk;
  return SurfaceKind::holed;
}

SurfaceKind require_same_kind(const InputMesh& source, const InputMesh& target) {
  // A mismatch first: no version of metamorph will morph a sphere into a torus, while two tori
  // are only not supported yet.
  if (source.topology.genus != target.topology.genus ||
      source.topology.boundary_loops.size() != target.topology.boundary_loops.size())
    throw InputError(
        target.file,
        "is " + describe(target.topology) + " but the source " + source.file.string() + " is " +
            describe(source.topology) + "; both must be of the same kind" +
            (repair_would_match_kinds(source, target) ? " (--repair fixes this)" : ""));
  if (surface_kind(source.topology) == SurfaceKind::other)
    throw NotSupportedError(source.file,
                            "is " + describe(source.topology) +
                                "; metamorph morphs genus-0 meshes (closed or with boundary loops) "
                                "and closed meshes of any genus");
  return surface_kind(source.topology);
}

}  // namespace metamorph
