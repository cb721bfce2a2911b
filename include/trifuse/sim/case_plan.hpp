// CasePlan: which cases a simulation produces, per variant: the paper's 126-case grid, the
// river field test, off-grid positions, moving leaders. Each case gets a stable id and index
// (its random streams derive from the index, so a subset or a reordering changes nothing else).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trifuse/core/direction.hpp"
#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse::sim {

enum class Variant { kPaper, kField, kOffgrid, kFaults, kTrajectory };

/// Where the leaders are put.
struct CasePlanOptions {
  std::vector<double> grid_x_m = {0.40, 0.60, 0.80, 1.00, 1.20, 1.40, 1.60};
  std::vector<double> grid_y_m = {0.70, 0.90, 1.70, 1.90, 2.90, 3.10};
  std::vector<Direction> directions = {Direction::kLeft, Direction::kStraight, Direction::kRight};
  double turn_heading_deg = 45.0;  ///< |heading| of the L and R cases
  /// field: the river test's locations (x, y) [E: the paper's figure gives no numbers].
  std::vector<Eigen::Vector2d> field_locations_m = {{0.6, 0.9}, {1.0, 0.9}, {1.4, 0.9},
                                                    {0.6, 1.9}, {1.0, 1.9}, {1.4, 1.9}};
  /// offgrid: how many positions, drawn uniformly inside the grid's bounds.
  int offgrid_count = 126;
  double offgrid_heading_jitter_deg = 5.0;
  /// Keep only the first N cases (0 = all); for smoke runs.
  int limit = 0;
  /// Keep only these case ids (empty = all).
  std::vector<std::string> only;

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("grid_x_m", grid_x_m, "lateral grid positions [m]");
    v("grid_y_m", grid_y_m, "forward grid positions [m]");
    v("directions", directions, "actions per location: L, S, R");
    v("turn_heading_deg", turn_heading_deg, "heading magnitude of turning cases [deg]");
    v("field_locations_m", field_locations_m, "river test locations (x, y) [m]");
    v("offgrid_count", offgrid_count, "number of off-grid cases");
    v("offgrid_heading_jitter_deg", offgrid_heading_jitter_deg, "uniform heading jitter of off-grid cases [deg]");
    v("limit", limit, "keep only the first N cases (0: all)");
    v("only", only, "keep only these case ids (empty: all)");
  }
};

/// One case to simulate.
struct CaseSpec {
  std::string id;
  std::uint64_t index = 0;  ///< seeds the case's random streams
  GroundTruth truth;        ///< initial truth (the whole case for a static leader)
};

/// Heading of an action: L = +turn, S = 0, R = -turn (from +y toward -x).
double heading_for(Direction d, double turn_heading_deg);

/// The cases of a variant, in dataset order.
std::vector<CaseSpec> plan_cases(Variant variant, const CasePlanOptions& options, std::uint64_t seed);

}  // namespace trifuse::sim

namespace trifuse::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<trifuse::sim::Variant> {
  static std::vector<std::pair<trifuse::sim::Variant, const char*>> items() {
    using V = trifuse::sim::Variant;
    return {{V::kPaper, "paper"}, {V::kField, "field"}, {V::kOffgrid, "offgrid"}, {V::kFaults, "faults"},
            {V::kTrajectory, "trajectory"}};
  }
};
}  // namespace trifuse::config
