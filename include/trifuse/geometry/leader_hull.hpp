// LeaderHullOptions: the leader's tail as the acoustic estimator models it, in dimensions a
// user measures with a ruler. The rangers' echo comes off the nearest surface of this body (or
// of the frame's posts beside it), not off the reference point the truth records.
#pragma once

#include <vector>

#include "trifuse/core/problem.hpp"

namespace trifuse::geometry {

/// The leader's body in its own frame: origin at the reference point (centre of the propeller
/// plane, the tail end that faces the follower), "along" the leader's heading (away from the
/// follower), "lateral" to its right, "up" vertical. Every length is in metres.
struct LeaderHullOptions {
  double hull_diameter_m = 0.11;       ///< the hull cylinder's diameter
  double hull_length_m = 0.30;         ///< its length along the heading
  double hull_start_m = 0.0;           ///< along-offset of the hull's tail end from the propeller plane
  double propeller_diameter_m = 0.045; ///< each thruster is a cylinder of the propeller's diameter
  double thruster_spacing_m = 0.10;    ///< lateral distance between the two thrusters' axes
  double thruster_length_m = 0.05;     ///< thruster length along the heading, from the propeller plane
  bool model_posts = true;             ///< the frame's vertical posts beside the hull echo too
  double post_lateral_m = 0.15;        ///< lateral offset of each post from the hull axis
  double post_along_m = 0.15;          ///< along-offset of the posts from the propeller plane
  double post_diameter_m = 0.02;       ///< post profile width

  std::vector<Problem> validate() const;
  template <class V>
  void fields(V& v) {
    v("hull_diameter_m", hull_diameter_m, "diameter of the leader's hull cylinder [m]");
    v("hull_length_m", hull_length_m, "length of the hull along the heading [m]");
    v("hull_start_m", hull_start_m, "along-offset of the hull's tail end from the propeller plane [m]");
    v("propeller_diameter_m", propeller_diameter_m, "propeller (and thruster) diameter [m]");
    v("thruster_spacing_m", thruster_spacing_m, "lateral distance between the thrusters' axes [m]");
    v("thruster_length_m", thruster_length_m, "thruster length along the heading [m]");
    v("model_posts", model_posts, "model the echoes of the frame's vertical posts");
    v("post_lateral_m", post_lateral_m, "lateral offset of each frame post from the hull axis [m]");
    v("post_along_m", post_along_m, "along-offset of the frame posts from the propeller plane [m]");
    v("post_diameter_m", post_diameter_m, "width of the frame posts [m]");
  }
};

}  // namespace trifuse::geometry
