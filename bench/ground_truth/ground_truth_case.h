#pragma once
// One ground-truth correspondence case: a source mesh, a target made from it by a known
// operation (remeshing, a similarity, a mirror, a bend), the true image of every source vertex
// on the target, and landmark pairs carried through that true map, written as a folder that
// bench/correspondence_eval.py reads.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph::ground_truth {

enum class CaseKind {
  remesh_half,       ///< the surface remeshed to 0.5x the vertices
  remesh_double,     ///< ... to 2x
  similarity,        ///< remeshed, then a random rotation, scale in [0.1, 10], translation
  mirror,            ///< remeshed, x -> -x (faces flipped): only orientation is checked
  mirror_symmetric,  ///< the source made mirror-symmetric, target its remeshed mirror image
  bend,              ///< remeshed, then a smooth bend field along the longest axis
  joint,             ///< remeshed, then the limbs tilted at a joint
  stretch,           ///< remeshed, then 1.5x along one principal axis and a random similarity
};

/// "remesh-half", "remesh-double", "similarity", "mirror", "mirror-symmetric", "bend", "joint",
/// "stretch".
std::string_view case_name(CaseKind kind);
/// The kind of a name from case_name.
/// \throw UsageError for an unknown name.
CaseKind case_kind(std::string_view name);
/// All kinds in the order above.
std::vector<CaseKind> all_case_kinds();

struct CaseOptions {
  std::uint64_t seed = 1;       ///< the similarity's randomness
  double bend_degrees = 35.0;   ///< angle at each end of the bend field
  double joint_degrees = 35.0;  ///< lean of the limbs beyond the joint
  /// The stretch case's scale along the principal axes, longest first.
  std::array<double, 3> stretch_factors{1.5, 1.0, 1.0};
  /// Vertex count of the remeshed copy in the deformed cases, relative to the source; 0: the
  /// source's own mesh (vertices and faces shuffled only).
  double remesh_factor = 1.0;
  int fallback_landmarks = 8;  ///< farthest-point landmarks when none are given
};

struct LandmarkPair {
  int source = 0;
  int target = 0;
  std::string note;
};

struct GroundTruthCase {
  CaseKind kind = CaseKind::remesh_half;
  TriangleMesh source, target;
  /// Per source vertex its true image on the target (absent for `mirror`, where only the
  /// orientation of a map is known to be right or wrong).
  std::optional<std::vector<Vec3>> true_map;
  /// `mirror` and `mirror_symmetric`: the reflected map (wrong by construction), for checking
  /// the checker.
  std::optional<std::vector<Vec3>> reflected_map;
  std::vector<LandmarkPair> landmarks;  ///< source landmark -> target vertex nearest its image
  nlohmann::json parameters;            ///< what was done, for case.json
};

/// Builds the case. `landmarks` are source vertices with a note each (e.g. from a --pairs file);
/// when empty, options.fallback_landmarks farthest-point vertices are used. The
/// mirror_symmetric case replaces the source (its vertices are new) and uses farthest points.
/// \pre `source` is a valid closed genus-0 mesh; landmark indices are valid.
/// \throw InputError when remeshing or symmetrizing the mesh fails.
GroundTruthCase make_case(const TriangleMesh& source, CaseKind kind,
                          const std::vector<LandmarkPair>& landmarks, const CaseOptions& options);

/// Writes source.off, target.off, true_map.txt / reflected_map.txt (one `x y z` line per source
/// vertex, the format of `metamorph match`'s source_to_target.txt), landmarks.pairs and
/// case.json into `folder` (created).
/// \throw InputError naming the file that cannot be written.
void write_case(const std::filesystem::path& folder, const GroundTruthCase& gt_case);

}  // namespace metamorph::ground_truth
