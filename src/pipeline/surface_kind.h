#pragma once
// Which pipeline a pair of meshes takes: disks, closed genus 0, several boundary loops, closed
// genus g (both meshes must be of the same kind).

#include "mesh/mesh_topology.h"
#include "pipeline/input_mesh.h"

namespace metamorph {

/// What kind of surface a mesh is, for choosing the pipeline.
/// `holed`: genus 0 with two or more boundary loops (pipeline/open_surface.h); `closed_genus`:
/// closed of genus g >= 1 (pipeline/genus_pipeline.h); `open_genus`: genus g >= 1 with boundary
/// loops (the same pipeline, its loops cut to the holes too).
enum class SurfaceKind { disk, closed_sphere, holed, closed_genus, open_genus, other };
SurfaceKind surface_kind(const MeshTopology& topology);

/// Checks that source and target are of the same supported kind.
/// \throw InputError naming the target for a kind mismatch (closed vs open, genus, boundary
///        loops); NotSupportedError for higher genus.
SurfaceKind require_same_kind(const InputMesh& source, const InputMesh& target);

}  // namespace metamorph
