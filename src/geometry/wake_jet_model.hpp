// The wake_fit estimator's own model of what the follower's pressure ports read in the leader's
// propeller wake, templated on the scalar so that Ceres can differentiate it (private header).
//
// Each pushing thruster blows a turbulent round jet back toward the follower. Along the jet axis
// (distance s from the propeller plane) the half-velocity radius grows linearly from a finite
// core, b(s)^2 = b0^2 + (k s)^2, and momentum conservation fixes the centreline speed:
// u_c(s) b(s) = G sqrt(tau) (G the calibrated jet strength, tau the thrust scale). The mean speed
// is Gaussian across the jet, u = u_c exp(-ln2 r^2 / b^2); the turbulence u_rms = I(s) u_c
// exp(-ln2 r^2 / (w b)^2) has its own width, and its intensity I(s) = I (1 + s / L) grows
// downstream (a jet's turbulence develops from its core). A port reads R(c) 0.5 rho (u + u')^2, R the port's
// response to flow arriving at angle acos(c) to its inward normal (1 head on, a side
// coefficient for flow along the face). Reversed thrusters blow away from the follower and are
// not modelled. The window's features are each port's mean and its fluctuation (RMS of the
// sample-to-sample differences over sqrt 2, which the slow sensor drift does not reach).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace trifuse::geometry::wake {

/// Number of calibrated model constants (see Const).
constexpr int kConstCount = 8;
/// Index of each constant in the calibration parameter block (logs keep them positive).
enum Const : int {
  kLogSpread = 0,          ///< log k: half-velocity radius growth per metre of jet
  kLogCoreRadius = 1,      ///< log b0 [m]
  kLogStrength = 2,        ///< log G [m^2/s]: u_c b at thrust scale 1
  kLogTurbulence = 3,      ///< log I: centreline turbulence intensity
  kSideCoefficient = 4,    ///< R for flow along the port face
  kJetHeight = 5,          ///< jet axis height above the head frame origin [m]
  kLogTurbulenceWidth = 6,  ///< log w: turbulence profile width over the mean profile's
  kLogTurbulenceGrowth = 7  ///< log L: the intensity grows as I (1 + s / L) along the jet [m]
};

/// Pose parameter block of one hypothesis fit: leader x, y [m, world], heading [rad, from +y
/// toward -x], log thrust scale.
constexpr int kPoseCount = 4;

/// Which thrusters push toward the follower under a direction hypothesis.
struct JetSet {
  bool left = true;   ///< thruster #1 (the leader's left)
  bool right = true;  ///< thruster #2
};
/// L: #1 reversed, S: both push, R: #2 reversed (index as Direction: 0 L, 1 S, 2 R).
inline JetSet jets_for(int direction) { return {direction != 0, direction != 2}; }

/// The ports in the world frame and the fixed constants of the geometry.
struct PortGeometry {
  std::vector<Eigen::Vector3d> position_world_m;
  std::vector<Eigen::Vector3d> facing_world;  ///< outward unit normals
  double head_z_m = 0.25;                     ///< height of the head frame origin
  double half_spacing_m = 0.05;               ///< half the distance between the thrusters
  double rho_kg_m3 = 998.0;
  std::size_t size() const { return position_world_m.size(); }
};

/// Adds one jet's mean load and fluctuation variance at port k to mean and var.
template <class T>
void add_jet(const PortGeometry& g, std::size_t k, const T& ox, const T& oy, const T& oz, const T& ax,
             const T& ay, const T& strength, const T* c, T& mean, T& var) {
  using std::exp;
  using std::sqrt;
  const Eigen::Vector3d& q = g.position_world_m[k];
  const T vx = T(q.x()) - ox, vy = T(q.y()) - oy, vz = T(q.z()) - oz;
  const T s = vx * ax + vy * ay;  // distance along the jet axis (a is horizontal)
  if (!(s > T(1e-4))) return;     // the port is not downstream of this thruster
  const T r2_raw = vx * vx + vy * vy + vz * vz - s * s;
  const T r2 = r2_raw > T(0) ? r2_raw : T(0);
  const T spread = exp(c[kLogSpread]);
  const T core = exp(c[kLogCoreRadius]);
  const T b2 = core * core + spread * spread * s * s;
  const T uc = strength / sqrt(b2);
  const T ln2 = T(std::log(2.0));
  const T u = uc * exp(-ln2 * r2 / b2);
  const T w = exp(c[kLogTurbulenceWidth]);
  const T intensity = exp(c[kLogTurbulence]) * (T(1) + s / exp(c[kLogTurbulenceGrowth]));
  const T urms = intensity * uc * exp(-ln2 * r2 / (w * w * b2));
  // Flow direction a against the inward normal -n: cosine of the angle of incidence.
  const Eigen::Vector3d& n = g.facing_world[k];
  const T cosi = -(ax * T(n.x()) + ay * T(n.y()));
  const T side = c[kSideCoefficient] * (T(1) - cosi * cosi);
  const T resp = cosi > T(0) ? cosi * cosi + side : side;
  const T rho = T(g.rho_kg_m3);
  mean += resp * T(0.5) * rho * (u * u + urms * urms);
  var += resp * resp * rho * rho * urms * urms * (u * u + T(0.5) * urms * urms);
}

/// Predicted per-port mean load [Pa] and fluctuation variance [Pa^2] (the turbulence's part only)
/// for pose p = (x, y, heading, log thrust) under the hypothesis' jets.
template <class T>
void predict(const PortGeometry& g, const JetSet& jets, const T* p, const T* c, T* mean, T* var) {
  using std::cos;
  using std::exp;
  using std::sin;
  const T ch = cos(p[2]), sh = sin(p[2]);
  const T ax = sh, ay = -ch;  // jets blow backwards: -forward, forward = (-sin, cos)
  const T strength = exp(c[kLogStrength]) * exp(T(0.5) * p[3]);
  const T oz = T(g.head_z_m) + c[kJetHeight];
  const T hx = T(g.half_spacing_m) * ch, hy = T(g.half_spacing_m) * sh;  // right = (cos, sin)
  for (std::size_t k = 0; k < g.size(); ++k) {
    mean[k] = T(0);
    var[k] = T(0);
    if (jets.left) add_jet(g, k, p[0] - hx, p[1] - hy, oz, ax, ay, strength, c, mean[k], var[k]);
    if (jets.right) add_jet(g, k, p[0] + hx, p[1] + hy, oz, ax, ay, strength, c, mean[k], var[k]);
  }
}

/// The window's features and the weights of their residuals.
struct FrameData {
  Eigen::VectorXd mean_pa;    ///< per-port window mean
  Eigen::VectorXd fluct_pa;   ///< per-port fluctuation (difference RMS / sqrt 2)
  Eigen::VectorXd mean_sd_pa;   ///< SD of each mean residual
  Eigen::VectorXd fluct_sd_pa;  ///< SD of each fluctuation residual
  double still_fluct_pa = 3.0;  ///< fluctuation of a port in still water
};

/// Residuals of one frame: 2 x ports, (observed - predicted) / SD, means first.
template <class T>
void frame_residuals(const PortGeometry& g, const JetSet& jets, const FrameData& f, const T* p, const T* c,
                     T* residuals) {
  using std::sqrt;
  const std::size_t n = g.size();
  constexpr std::size_t kMaxPorts = 64;
  std::array<T, kMaxPorts> mean, var;
  predict(g, jets, p, c, mean.data(), var.data());
  const T still2 = T(f.still_fluct_pa * f.still_fluct_pa);
  for (std::size_t k = 0; k < n; ++k) {
    residuals[k] = (T(f.mean_pa[k]) - mean[k]) / T(f.mean_sd_pa[k]);
    residuals[n + k] = (T(f.fluct_pa[k]) - sqrt(still2 + var[k])) / T(f.fluct_sd_pa[k]);
  }
}

/// Ceres functor: one frame's residuals over the pose, constants fixed (the estimator's fit).
struct PoseCost {
  PoseCost(const PortGeometry* g, JetSet jets, const FrameData* f, const double* consts)
      : g_(g), jets_(jets), f_(f) {
    for (int i = 0; i < kConstCount; ++i) c_[i] = consts[i];
  }
  template <class T>
  bool operator()(const T* p, T* residuals) const {
    std::array<T, kConstCount> c;
    for (int i = 0; i < kConstCount; ++i) c[i] = T(c_[i]);
    frame_residuals(*g_, jets_, *f_, p, c.data(), residuals);
    return true;
  }
  const PortGeometry* g_;
  JetSet jets_;
  const FrameData* f_;
  std::array<double, kConstCount> c_{};
};

/// Ceres functor: one frame's residuals over the constants, pose fixed at the truth (fit()).
struct ConstantsCost {
  ConstantsCost(const PortGeometry* g, JetSet jets, const FrameData* f, const Eigen::Vector4d& pose)
      : g_(g), jets_(jets), f_(f), pose_(pose) {}
  template <class T>
  bool operator()(const T* c, T* residuals) const {
    const std::array<T, kPoseCount> p = {T(pose_[0]), T(pose_[1]), T(pose_[2]), T(pose_[3])};
    frame_residuals(*g_, jets_, *f_, p.data(), c, residuals);
    return true;
  }
  const PortGeometry* g_;
  JetSet jets_;
  const FrameData* f_;
  Eigen::Vector4d pose_;
};

/// Ceres functor: a Gaussian prior on one parameter, (value - centre) / sd.
struct ScalarPrior {
  ScalarPrior(int index, double centre, double sd) : index_(index), centre_(centre), sd_(sd) {}
  template <class T>
  bool operator()(const T* p, T* residual) const {
    residual[0] = (p[index_] - T(centre_)) / T(sd_);
    return true;
  }
  int index_;
  double centre_;
  double sd_;
};

/// Ceres functor: a bivariate Gaussian prior on (x, y), whitened: L^-1 ((x, y) - mean) with
/// L L^T the prior covariance.
struct PositionPrior {
  PositionPrior(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance)
      : mean_(mean), whiten_(covariance.llt().matrixL().solve(Eigen::Matrix2d::Identity())) {}
  template <class T>
  bool operator()(const T* p, T* residual) const {
    const T dx = p[0] - T(mean_.x()), dy = p[1] - T(mean_.y());
    residual[0] = T(whiten_(0, 0)) * dx + T(whiten_(0, 1)) * dy;
    residual[1] = T(whiten_(1, 0)) * dx + T(whiten_(1, 1)) * dy;
    return true;
  }
  Eigen::Vector2d mean_;
  Eigen::Matrix2d whiten_;
};

}  // namespace trifuse::geometry::wake
