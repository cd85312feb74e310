#pragma once
// The one-disk pair of a genus-g mesh pair (issue 17, docs/architecture.md "Closed meshes of
// genus g"): each mesh cut into a disk (layout/hole_arcs.h: the loops, and with holes the arcs
// to them and their rims), both disks one patch pair in a polygon domain whose sides are the
// cut paths. The two copies of every loop or arc vertex are one global vertex with one side
// parameter (s on the side that walks the path forwards, exactly 1 - s backwards), matched
// once per path, so the glued frames close up again; a rim is one side, walked once, and stays
// a boundary loop.

#include <filesystem>
#include <vector>

#include "core/outcome.h"
#include "layout/hole_arcs.h"
#include "pipeline/patch_pipeline.h"

namespace metamorph {

/// One mesh cut open: its cut paths, their side parameters, the disk's boundary layout.
struct CutSurface {
  DiskCut system;
  std::vector<std::vector<double>> params;  ///< per path, per vertex of it
  BoundaryLayout layout;
};

/// The side parameters and boundary layout of a cut mesh.
/// \return the Failure naming `file` for a path too short to parameterize or an interior edge
///         of the disk that joins two vertices of one side
Outcome<CutSurface> cut_of(const TriangleMesh& mesh, DiskCut system,
                           const std::filesystem::path& file);

/// `input` refined to `mesh` (Steiner vertices appended), the same file.
InputMesh refined(const InputMesh& input, TriangleMesh mesh);

/// The two disks as one patch pair (`sm`, `tm`: the refined meshes they cut) into `out`.
/// \return the Failure of embed_disk (a long-armed disk at genus 3 and more folds over)
Status one_disk(SurfacePair& out, const InputMesh& source, const InputMesh& target, TriangleMesh sm,
                TriangleMesh tm, const CutSurface& s, const CutSurface& t, VertexPair base,
                const ClosedLayoutOptions& options);

}  // namespace metamorph
