// AcousticEchoModel: what the acoustic estimator knows of one ping per ranger: which readings
// are usable, which match the pool's background, and which part of the leader (hull, thrusters,
// frame posts) an echo most likely came from at a given pose, with its calibrated correction and
// noise. Shared by estimate() and fit().
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "beam_background.hpp"
#include "leader_hull_model.hpp"
#include "trifuse/core/observation.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/geometry/acoustic_trilateration.hpp"

namespace trifuse::geometry {

/// One ranger's beam in the world frame.
struct AcousticBeam {
  Eigen::Vector3d origin_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitY();
  double half_angle_rad = 0.3;
  double min_range_m = 0.1;
  double max_range_m = 5.0;
  BeamBackground background;
  double cos_outer_edge = 0.0;  ///< cos(half angle + cone margin): a part beyond it is not heard
  double cos_inner_edge = 0.0;  ///< cos(half angle - cone margin): a part within it must be heard
};

/// What one reading is.
enum class EchoClass { kNoEcho, kStale, kOutOfLimits, kBackground, kCandidate };

/// The part of the leader an echo is assigned to, and the numbers of that assignment.
struct EchoAssociation {
  HullPart part = HullPart::kHull;
  double model_range_m = 0.0;      ///< range to that part's nearest surface
  double corrected_range_m = 0.0;  ///< reading less the calibrated correction
  double sigma_m = 0.0;            ///< noise + model error at this range
};

class AcousticEchoModel {
 public:
  AcousticEchoModel(const SensorRig& rig, const AcousticTrilaterationOptions& options, const EnvironmentMap& map);

  const std::vector<AcousticBeam>& beams() const { return beams_; }
  const AcousticTrilaterationOptions& options() const { return options_; }
  /// Height of the leader's reference point in the world [m].
  double target_z_m() const { return target_z_m_; }

  /// Sorts each reading into a class; returns the reason when the readings cannot be used at all
  /// (wrong size, infinite values, negative ages).
  std::optional<std::string> classify(const RangeReadings& readings, std::vector<EchoClass>& classes) const;
  /// The readings the estimator works on: with ping_consensus, each ranger's consensus of its
  /// fresh pings (consensus_ranges), else the latest pings. The reason when the pings are malformed.
  std::optional<std::string> readings(const RangeReadings& in, RangeReadings& out) const;

  /// Total SD [m] of an echo at range r: noise(r) and model error in quadrature.
  double sigma_m(double range_m, const AcousticCalibration& cal) const;
  /// Correction [m] (bias) of ranger i's echo off `part` seen at `aspect_rad`, for a leader at `xy`
  /// with heading `heading_rad`: global biases plus the kernel-smoothed local offsets. `exclude_x/y`
  /// leave out the local offsets recorded at that position (leave-one-out in fit()).
  double correction_m(int ranger, HullPart part, double aspect_rad, const Eigen::Vector2d& xy, double heading_rad,
                      const AcousticCalibration& cal, const Eigen::Vector2d* exclude = nullptr) const;
  /// Global part of the correction only (per-ranger bias, aspect table, post bias).
  double global_correction_m(int ranger, HullPart part, double aspect_rad, const AcousticCalibration& cal) const;
  /// Index of the heading hypothesis within 1 deg of `heading_rad`, or -1.
  int heading_index(double heading_rad) const;
  /// HeadingAxes(heading_rad): the hypotheses' own, computed once, when it is one of their angles.
  HeadingAxes axes(double heading_rad) const;
  /// The hypothesis nearest `heading_rad` when it is nearer than half the gap to any other (a
  /// turning leader counts for the hypothesis it is passing); -1 otherwise.
  int nearest_heading_index(double heading_rad) const;

  /// The part within ranger i's cone whose (corrected) range is closest to `range_m`, when it is
  /// within `gate_m` + gate_sigma sigma; std::nullopt when none is.
  std::optional<EchoAssociation> associate(int ranger, double range_m, const Eigen::Vector2d& xy, double heading_rad,
                                           const AcousticCalibration& cal, double gate_m) const;
  /// The same with the heading's axes computed already (they must be those of `heading_rad`).
  std::optional<EchoAssociation> associate(int ranger, double range_m, const Eigen::Vector2d& xy, double heading_rad,
                                           const HeadingAxes& axes, const AcousticCalibration& cal, double gate_m) const;
  /// Every part within ranger i's cone that explains `range_m` within the gate (as associate()
  /// gates it), in part order: the alternatives an echo's association has at that pose. With
  /// `cone_slack_rad` > 0, instead the parts that would explain it were the cone wider by that
  /// much: outside the cone (beyond the margin), within the slack.
  std::vector<EchoAssociation> associations(int ranger, double range_m, const Eigen::Vector2d& xy, double heading_rad,
                                            const AcousticCalibration& cal, double gate_m,
                                            double cone_slack_rad = 0.0) const;
  /// The parts a beam that heard only the background must not have inside its cone: the body
  /// (hull, thrusters) and, with hull.model_posts and silent_cone_excludes_posts, the frame posts.
  const std::vector<HullPart>& audible_parts() const { return audible_parts_; }
  /// True when `p` is one of audible_parts(): a part that answers a beam whose cone holds it.
  bool is_audible(HullPart p) const { return audible_[static_cast<std::size_t>(p)]; }
  /// True when one of audible_parts() is inside ranger i's cone by more than the margin and
  /// within its range limits: such a beam must have heard the leader.
  bool audible_part_inside_cone(int ranger, const Eigen::Vector2d& xy, double heading_rad) const;
  bool audible_part_inside_cone(int ranger, const Eigen::Vector2d& xy, const HeadingAxes& axes) const;
  /// Angle [rad] from ranger i's axis to the nearest point of `part`.
  double part_off_axis_rad(int ranger, HullPart part, const Eigen::Vector2d& xy, double heading_rad) const;
  /// Range to the nearest point of `part` from ranger i (no correction).
  double part_range_m(int ranger, HullPart part, const Eigen::Vector2d& xy, double heading_rad) const;

 private:
  /// What associate() and associations() share: each part's range from ranger i, and whether it
  /// may ring the beam (inside the cone, and not behind an audible part surely inside it).
  struct EchoCandidates {
    int parts = 0;
    double sigma_m = 0.0, gate_m = 0.0;
    double model_m[kHullPartCount] = {};
    bool may_ring[kHullPartCount] = {};
    /// With a cone wider than the beam's (a slack): the part is beyond the beam's own edge.
    bool beyond_edge[kHullPartCount] = {};
  };
  EchoCandidates echo_candidates(int ranger, double range_m, const Eigen::Vector2d& xy, const HeadingAxes& axes,
                                 double gate_m, const AcousticCalibration& cal, double cos_outer_edge) const;

  AcousticTrilaterationOptions options_;
  std::vector<AcousticBeam> beams_;
  double target_z_m_ = 0.0;
  std::vector<double> heading_rad_;  ///< the hypotheses [rad]
  std::vector<HeadingAxes> heading_axes_;  ///< their axes
  bool distinct_headings_ = true;    ///< no two hypotheses within 2 deg: heading_index() may match exactly
  std::vector<HullPart> audible_parts_;  ///< audible_parts(): fixed by the options at construction
  std::array<bool, kHullPartCount> audible_{};  ///< is_audible(), per part: the same list as flags
};

/// An AcousticCalibration with the options' defaults for `rangers` rangers.
AcousticCalibration default_calibration(const AcousticTrilaterationOptions& options, std::size_t rangers);

}  // namespace trifuse::geometry
