// Sensor health checks: a live sensor passes, each fault is named.
#include "trifuse/core/sensor_health.hpp"

#include <gtest/gtest.h>

namespace trifuse {
namespace {

TEST(SensorHealth, PressurePortsSaturatedOrStuckAreNamedAndLivePortsPass) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(9, 64) * 3.0;
  EXPECT_EQ(pressure_port_fault(p, 5000.0, 10), "");
  p(7, 30) = 6000.0;
  EXPECT_NE(pressure_port_fault(p, 5000.0, 10).find("port 7"), std::string::npos);
  p(7, 30) = 0.0;
  p.row(2).tail(10).setConstant(4.0);
  EXPECT_NE(pressure_port_fault(p, 5000.0, 10).find("port 2 is stuck"), std::string::npos);
  EXPECT_EQ(pressure_port_fault(p, 5000.0, 11), "") << "a run of 10 is not a run of 11";
  EXPECT_EQ(pressure_port_fault(p, 5000.0, 0), "") << "0 turns the stuck test off";
}

TEST(SensorHealth, BlackAndFrozenImages) {
  cv::Mat live(24, 32, CV_8UC3);
  cv::randu(live, cv::Scalar::all(20), cv::Scalar::all(200));
  EXPECT_EQ(black_image_fault(live, 2.0), "");
  EXPECT_NE(black_image_fault(cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 1, 1)), 2.0).find("black"), std::string::npos);
  EXPECT_NE(black_image_fault(cv::Mat(), 2.0).find("empty"), std::string::npos);
  EXPECT_NE(frozen_image_fault(live, live.clone()).find("frozen"), std::string::npos);
  cv::Mat next = live.clone();
  next.at<cv::Vec3b>(3, 4)[1] ^= 1;  // one bit of sensor noise is a live camera
  EXPECT_EQ(frozen_image_fault(next, live), "");
  EXPECT_EQ(frozen_image_fault(live, cv::Mat()), "") << "no previous frame: cannot tell";
}

}  // namespace
}  // namespace trifuse
