#pragma once
// Priority control functions (paper section 3.5): four monotone maps [0,1] -> [0,1] applied to
// the normalized priorities of source vertices (VRO order), source edges (dissolve order),
// target vertices (VSO order) and target edges (creation order).

#include <string>
#include <utility>
#include <vector>

namespace metamorph {

/// A monotone piecewise-linear curve through control points (x strictly increasing from 0 to 1,
/// y non-decreasing in [0, 1]).
class PriorityCurve {
 public:
  PriorityCurve();  ///< identity
  /// \throw UsageError for fewer than two points, x not strictly increasing from 0 to 1,
  ///        y outside [0, 1] or decreasing.
  explicit PriorityCurve(std::vector<std::pair<double, double>> points);
  /// Parses "x:y,x:y,...", e.g. "0:0,0.5:0.2,1:1".
  /// \throw UsageError naming the text and the problem.
  static PriorityCurve parse(const std::string& text);

  double operator()(double p) const;
  const std::vector<std::pair<double, double>>& points() const { return points_; }
  std::string to_string() const;

 private:
  std::vector<std::pair<double, double>> points_;
};

struct PriorityControl {
  PriorityCurve source_vertices;  ///< pcf_v^S
  PriorityCurve source_edges;     ///< pcf_e^S
  PriorityCurve target_vertices;  ///< pcf_v^T
  PriorityCurve target_edges;     ///< pcf_e^T
};

/// Names of the presets, in documentation order.
const std::vector<std::string>& priority_control_presets();

/// linear (Fig. 7d), ease (Fig. 7e), split (Fig. 7c), subdivide (Fig. 7b).
/// \throw UsageError for an unknown name.
PriorityControl priority_control_preset(const std::string& name);

}  // namespace metamorph
