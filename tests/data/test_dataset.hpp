// Shared fixtures of the data-layer tests: a temporary directory and a small synthetic dataset
// written with DatasetWriter, whose values the tests can compute by hand.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "trifuse/data/data_problem.hpp"
#include "trifuse/data/dataset_writer.hpp"

namespace trifuse::data::testing {

namespace fs = std::filesystem;

/// Every problem of a check, one a line (a test's failure message).
inline std::string all_text(const std::vector<DataProblem>& ps) {
  std::string s;
  for (const auto& p : ps) s += p.to_string() + "\n";
  return s;
}

/// A fresh directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("trifuse_data_") + (info ? std::string(info->test_suite_name()) + "_" + info->name() : "x");
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  std::string sub(const std::string& rel) const { return (path_ / rel).string(); }

 private:
  fs::path path_;
};

inline double range_of_ping(int i) { return 0.5 + 0.01 * i; }
inline double ping_time(int i) { return 0.05 * i; }
/// Pressure of port `port` in row j of the synthetic cases: still rows j < 10 alternate -1/+1
/// around 101325 + 100 port; later rows add 5 j + port.
inline double pressure_at(int j, int port) {
  const double base = 101325.0 + 100.0 * port;
  if (j < 10) return base + (j % 2 ? 1.0 : -1.0);
  return base + 5.0 * j + port;
}
inline double pressure_time(int j) { return 0.1 * j; }

/// A smooth synthetic BGR image, distinct per frame and eye.
inline cv::Mat synthetic_image(int frame, bool left) {
  cv::Mat img(24, 32, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(4 * x + 10 * frame), static_cast<uchar>(6 * y + (left ? 0 : 60)),
                                          static_cast<uchar>(100 + 2 * x + 2 * y));
  return img;
}

inline DatasetHeader small_header(ImageFormat format) {
  DatasetHeader h;
  h.seed = 1234567890123ULL;
  h.generator = YAML::Load("{variant: paper, frames_per_case: 3, water: {name: pool}}");
  h.image_format = format;
  h.cases = {"c0", "c1", "c2"};
  return h;
}

/// Writes case c0 (static, L; 3 frames at 2.0, 2.25, 2.5 s; pings i = 0..59 at 0.05 i s, sensor
/// i % 4, range 0.5 + 0.01 i, ping 38 no echo; pressure rows j = 0..29 at 0.1 j s, still j < 10).
inline void write_c0(DatasetWriter& w) {
  CaseHeader h{"c0", {0.4, 0.7, M_PI / 4, Direction::kLeft}, YAML::Load("{water: pool, temperature_c: 20.5}")};
  auto sink = w.begin_case(h);
  for (int f = 0; f < 3; ++f) sink->add_frame(2.0 + 0.25 * f, synthetic_image(f, true), synthetic_image(f, false));
  for (int i = 0; i < 60; ++i)
    sink->add_range(ping_time(i), i % 4, i == 38 ? std::numeric_limits<double>::quiet_NaN() : range_of_ping(i));
  for (int j = 0; j < 30; ++j) {
    Eigen::VectorXd p(9);
    for (int k = 0; k < 9; ++k) p[k] = pressure_at(j, k);
    sink->add_pressure(pressure_time(j), p, j < 10);
  }
  sink->commit();
}

/// Case c1: a moving leader (truth.csv), ranger 3 silent after 1 s, 2 frames at 2.0 and 3.0 s.
inline void write_c1(DatasetWriter& w) {
  CaseHeader h{"c1", {1.0, 1.0, 0.0, Direction::kStraight}, YAML::Node(YAML::NodeType::Null)};
  auto sink = w.begin_case(h);
  sink->add_frame(2.0, synthetic_image(3, true), synthetic_image(3, false));
  sink->add_frame(3.0, synthetic_image(4, true), synthetic_image(4, false));
  for (int i = 0; i < 60; ++i)
    if (i % 4 != 3 || ping_time(i) <= 1.0) sink->add_range(ping_time(i), i % 4, range_of_ping(i));
  for (int j = 0; j < 30; ++j) {
    Eigen::VectorXd p(9);
    for (int k = 0; k < 9; ++k) p[k] = pressure_at(j, k);
    sink->add_pressure(pressure_time(j), p, j < 10);
  }
  sink->add_truth(0.0, {1.0, 1.0, 0.0, Direction::kStraight});
  sink->add_truth(2.0, {1.2, 1.4, 0.2, Direction::kLeft});
  sink->add_truth(3.0, {1.3, 1.6, 0.3, Direction::kLeft});
  sink->commit();
}

/// Case c2: 2 frames, no pings, pressure without still-water rows.
inline void write_c2(DatasetWriter& w) {
  CaseHeader h{"c2", {1.6, 3.1, -M_PI / 4, Direction::kRight}, YAML::Load("{water: river}")};
  auto sink = w.begin_case(h);
  sink->add_frame(0.5, synthetic_image(5, true), synthetic_image(5, false));
  sink->add_frame(1.0, synthetic_image(6, true), synthetic_image(6, false));
  for (int j = 0; j < 5; ++j) sink->add_pressure(0.2 * j, Eigen::VectorXd::Constant(9, 101000.0 + j), false);
  sink->commit();
}

/// Writes the three-case dataset into `dir`.
inline void write_small_dataset(const std::string& dir, ImageFormat format = ImageFormat::kPng) {
  DatasetWriter w(dir, small_header(format));
  write_c0(w);
  write_c1(w);
  write_c2(w);
  w.finish();
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}
/// Lines of a file without their newlines (a final line without newline included).
inline std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(read_text(path));
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}
inline void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  write_text(path, s);
}

}  // namespace trifuse::data::testing
