// OAFM, the paper's optical-acoustic fusion at the data level: every ranger whose filtered
// reading says it sees the target contributes a Gaussian blob where its beam's cross-section at
// that range lands in the camera image; the J blobs are joined into one Gaussian, normalized to
// [0, 1], and become the fourth (attention) channel of the RGB image: the network's RGBA input.
//
// Steps (../shared/design/NETWORK.md, section OAFM; paper section "Optical-Acoustic Information
// Fusion"):
// 1. filter: a reading counts when lower_m <= r <= upper_m (the paper's thresholds);
// 2. cone: the beam is a cone of the rig's half-angle along Ranger::axis_head(); its cross-section
//    at range r is the disc perpendicular to the axis at distance r, radius r tan(half-angle);
// 3. pinhole: the disc's rim, seen from the chosen eye (its offset from the ranger is the paper's
//    t_u^j, t_v^j), projects to bounds u_l..u_u, v_l..v_u (pixels at the network's input size);
// 4. mu = (upper + lower) / 2, sigma = (upper - lower) / gamma per axis;
// 5. joint over the J beams: mean of the means, sigma = sqrt(sum of sigma^2) per axis; J = 1 is the
//    single beam's Gaussian, J = 0 an all-zero channel;
// 6. the heatmap exp(-du^2 / 2 sigma_u^2 - dv^2 / 2 sigma_v^2), 1 at the joint mean, lies in [0, 1].
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "trifuse/core/config.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"

namespace trifuse::learned {

/// Where the ranges behind the heatmap come from.
enum class AcousticSampling {
  kMeasured,       ///< the observation's own (latest) readings
  kPaperGaussian,  ///< the paper's resampling: r ~ N(mu_a, sigma_a^2) of the case's filtered readings
};

/// Which eye's image carries the heatmap.
enum class Eye { kLeft, kRight };

/// Options of the heatmap (every [C] choice of NETWORK.md is a key).
struct OafmOptions {
  double gamma_u = 4.0;         ///< expansion factor along u: sigma_u = (u_u - u_l) / gamma_u
  double gamma_v = 4.0;         ///< expansion factor along v
  double lower_m = 0.10;        ///< filter: readings below this are not the target
  double upper_m = 3.30;        ///< filter: readings above this are not the target (the end wall)
  Eye eye = Eye::kLeft;         ///< the camera whose image the network sees
  int rim_samples = 90;         ///< points on the cross-section's rim for its projected bounds
  AcousticSampling acoustic_sampling = AcousticSampling::kMeasured;
  std::uint64_t sampling_seed = 1;   ///< seed of the paper_gaussian draws
  double min_valid_fraction = 0.5;   ///< paper_gaussian: a ranger sees the target in a case when
                                     ///< at least this share of its readings pass the filter

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("gamma_u", gamma_u, "expansion factor along u (sigma_u = width / gamma_u)");
    v("gamma_v", gamma_v, "expansion factor along v");
    v("lower_m", lower_m, "readings below this are filtered out [m]");
    v("upper_m", upper_m, "readings above this are filtered out (end wall) [m]");
    v("eye", eye, "camera whose image carries the heatmap: left | right");
    v("rim_samples", rim_samples, "points on the cross-section's rim used for its image bounds");
    v("acoustic_sampling", acoustic_sampling, "measured | paper_gaussian (per-case Gaussian resampling)");
    v("sampling_seed", sampling_seed, "seed of the paper_gaussian range draws");
    v("min_valid_fraction", min_valid_fraction,
      "paper_gaussian: share of a ranger's readings that must pass the filter for it to see the target");
  }
};

/// Bounds of one beam's cross-section in the image [px at the heatmap's size].
struct BeamBoundsPx {
  double u_lower = 0, u_upper = 0, v_lower = 0, v_upper = 0;
};

/// An axis-aligned Gaussian in the image [px at the heatmap's size].
struct ImageGaussian {
  double mu_u = 0, mu_v = 0, sigma_u = 1, sigma_v = 1;
};

/// Projects the cross-section of `ranger`'s cone at `range_m` into a pinhole camera whose optical
/// frame is `T_head_optical`. std::nullopt when part of the rim lies behind the camera.
std::optional<BeamBoundsPx> project_cross_section(const Ranger& ranger, double range_m,
                                                  const PinholeIntrinsics& intrinsics,
                                                  const Eigen::Isometry3d& T_head_optical, int rim_samples);

/// The paper's per-beam Gaussian from the bounds and the expansion factors.
ImageGaussian beam_gaussian(const BeamBoundsPx& bounds, double gamma_u, double gamma_v);

/// The paper's joint Gaussian of J beams (mean of means, root-sum-square sigma); nullopt for J = 0.
std::optional<ImageGaussian> joint_gaussian(const std::vector<ImageGaussian>& beams);

/// Renders a Gaussian as a CV_32FC1 image of `width` x `height`, 1 at the mean (values in [0, 1]);
/// nullopt renders all zeros.
cv::Mat render_heatmap(const std::optional<ImageGaussian>& g, int width_px, int height_px);

/// OAFM bound to a rig and the network's input size.
class Oafm {
 public:
  /// Throws ConfigError when the options are invalid or the rig's camera cannot be scaled.
  Oafm(const SensorRig& rig, int width_px, int height_px, OafmOptions options);

  /// Which rangers' readings pass the filter (finite, within [lower_m, upper_m]); size = rangers.
  std::vector<bool> sees_target(const Eigen::VectorXd& range_m) const;
  /// The joint Gaussian of the beams that see the target; nullopt for J = 0.
  std::optional<ImageGaussian> joint(const Eigen::VectorXd& range_m) const;
  /// The attention channel (CV_32FC1, input size, values in [0, 1]).
  cv::Mat heatmap(const Eigen::VectorXd& range_m) const;
  /// The RGBA input: `bgr` (8-bit, any size) resized to the input size as RGB in [0, 1], the
  /// heatmap as the fourth channel (CV_32FC4). Throws ModelError for an empty or non-8-bit image.
  cv::Mat rgba(const cv::Mat& bgr, const Eigen::VectorXd& range_m) const;

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  const OafmOptions& options() const { return options_; }
  std::size_t rangers() const { return rangers_.size(); }

 private:
  std::vector<Ranger> rangers_;
  PinholeIntrinsics intrinsics_;     ///< the eye's intrinsics scaled to the input size
  Eigen::Isometry3d T_head_optical_;
  OafmOptions options_;
};

/// The image resized to the input size as an RGB float image in [0, 1] (CV_32FC3).
cv::Mat resize_to_rgb(const cv::Mat& bgr, int width_px, int height_px);

}  // namespace trifuse::learned

namespace trifuse::config {
template <>
struct EnumNames<learned::AcousticSampling> {
  static std::vector<std::pair<learned::AcousticSampling, const char*>> items() {
    return {{learned::AcousticSampling::kMeasured, "measured"},
            {learned::AcousticSampling::kPaperGaussian, "paper_gaussian"}};
  }
};
template <>
struct EnumNames<learned::Eye> {
  static std::vector<std::pair<learned::Eye, const char*>> items() {
    return {{learned::Eye::kLeft, "left"}, {learned::Eye::kRight, "right"}};
  }
};
}  // namespace trifuse::config
