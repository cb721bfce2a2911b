// HeadMotion: the one model of the sensing head's motion (fixed in the pool, heaving in the river).
#include "trifuse/sim/head_motion.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "trifuse/core/sensor_rig.hpp"

namespace trifuse::sim {
namespace {

TEST(HeadMotion, HeavesWithTheWatersAmplitudeAndPeriodAtADrawnPhase) {
  const Eigen::Isometry3d T0 = SensorRig::paper_default().T_world_head_iso();
  const Water river = Water::river();  // 10 mm, 2.5 s
  Rng a(11), b(11), c(12);
  const HeadMotion ha(T0, river, a), hb(T0, river, b), hc(T0, river, c);
  EXPECT_EQ(ha.phase_rad(), hb.phase_rad());  // same stream, same phase
  EXPECT_NE(ha.phase_rad(), hc.phase_rad());
  EXPECT_GE(ha.phase_rad(), 0.0);
  EXPECT_LT(ha.phase_rad(), 2 * M_PI);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 250; ++k) {
    const double t = 0.01 * k;  // one period
    const double z = ha.heave_m(t);
    EXPECT_NEAR(z, 0.01 * std::sin(2 * M_PI * t / 2.5 + ha.phase_rad()), 1e-15);
    EXPECT_NEAR(ha.heave_m(t + 2.5), z, 1e-12);  // periodic
    lo = std::min(lo, z);
    hi = std::max(hi, z);
    const Eigen::Isometry3d T = ha.T_world_head_at(t);
    EXPECT_TRUE(T.linear().isApprox(T0.linear()));
    EXPECT_NEAR((T.translation() - T0.translation() - Eigen::Vector3d(0, 0, z)).norm(), 0.0, 1e-15);
  }
  EXPECT_NEAR(hi, 0.01, 1e-5);
  EXPECT_NEAR(lo, -0.01, 1e-5);
}

TEST(HeadMotion, StaysAtItsMountInThePoolAndDrawsThePhaseAnyway) {
  const Eigen::Isometry3d T0 = SensorRig::paper_default().T_world_head_iso();
  Rng a(5), b(5);
  const HeadMotion pool(T0, Water::pool(), a);
  for (double t : {0.0, 1.3, 47.0}) {
    EXPECT_EQ(pool.heave_m(t), 0.0);
    EXPECT_TRUE(pool.T_world_head_at(t).isApprox(T0, 0.0));
  }
  // One draw either way, so the stream's later draws do not depend on the water.
  b.uniform();
  EXPECT_EQ(a.next_u64(), b.next_u64());
}

}  // namespace
}  // namespace trifuse::sim
