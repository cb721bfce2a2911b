// Sensor health: the checks that tell a broken sensor from a quiet scene, shared by every
// estimator that reads the sensor (an estimator facing a broken sensor returns an invalid estimate
// naming it, rather than a confident number from garbage). Each returns "" when the sensor looks
// alive, else why not.
#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace trifuse {

/// A saturated port (|p| beyond `max_plausible_pa` anywhere in the window) or a stuck one (its
/// last `stuck_run_samples` samples identical; 0 turns the test off): live ports always carry
/// some noise. `p_rel_pa` is ports x samples.
std::string pressure_port_fault(const Eigen::MatrixXd& p_rel_pa, double max_plausible_pa, int stuck_run_samples);

/// A black image: the mean of every channel below `black_level` (8-bit units).
std::string black_image_fault(const cv::Mat& image, double black_level);

/// A frozen camera: `image` byte-identical to `previous` (a live sensor's noise never repeats).
std::string frozen_image_fault(const cv::Mat& image, const cv::Mat& previous);

}  // namespace trifuse
