// DatasetWriter -> DatasetReader round trip, byte determinism, thread safety, uncommitted cases.
#include "trifuse/data/dataset_writer.hpp"

#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "data/test_dataset.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_reader.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

std::map<std::string, std::string> all_files(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_text(e.path().string());
  return out;
}

TEST(DatasetWriter, HeaderRoundTrips) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kPng);
  const DatasetReader reader(tmp.str());
  const DatasetHeader& h = reader.header();
  EXPECT_EQ(h.format, "trifuse.dataset/1");
  EXPECT_EQ(h.created_by, DatasetHeader::default_created_by());
  EXPECT_NE(h.created_by.find("trifuse "), std::string::npos);
  EXPECT_EQ(h.seed, 1234567890123ULL);
  ASSERT_TRUE(h.generator.IsMap());
  EXPECT_EQ(h.generator["variant"].as<std::string>(), "paper");
  EXPECT_EQ(h.generator["water"]["name"].as<std::string>(), "pool");
  EXPECT_EQ(config::dump(h.rig.to_yaml()), config::dump(SensorRig::paper_default().to_yaml()));
  EXPECT_EQ(h.image_format, ImageFormat::kPng);
  EXPECT_EQ(h.jpeg_quality, 90);
  EXPECT_EQ(reader.case_ids(), (std::vector<std::string>{"c0", "c1", "c2"}));
  const std::string yaml = read_text(tmp.sub("dataset.yaml"));
  EXPECT_NE(yaml.find("format: trifuse.dataset/1"), std::string::npos);
  EXPECT_NE(yaml.find("format: png"), std::string::npos);
}

TEST(DatasetWriter, CaseFilesHoldExactValues) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kPng);
  const std::string frames = read_text(tmp.sub("cases/c0/frames.csv"));
  EXPECT_EQ(frames,
            "index,t_s,left,right\n"
            "0,2.0,camera/000000_left.png,camera/000000_right.png\n"
            "1,2.25,camera/000001_left.png,camera/000001_right.png\n"
            "2,2.5,camera/000002_left.png,camera/000002_right.png\n");
  const auto acoustic = read_lines(tmp.sub("cases/c0/acoustic.csv"));
  ASSERT_EQ(acoustic.size(), 61u);
  EXPECT_EQ(acoustic[0], "t_s,sensor,range_m");
  EXPECT_EQ(acoustic[1], "0.0,0,0.5");
  EXPECT_EQ(acoustic[39], "1.9000000000000001,2,nan");  // ping 38: no echo
  const auto pressure = read_lines(tmp.sub("cases/c0/pressure.csv"));
  EXPECT_EQ(pressure[0], "t_s,still,p0_pa,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa,p6_pa,p7_pa,p8_pa");
  EXPECT_EQ(pressure[1].substr(0, 20), "0.0,1,101324.0,10142");
  EXPECT_EQ(pressure[11].substr(0, 17), "1.0,0,101375.0,10");

  const DatasetReader reader(tmp.str());
  const CaseReader c0 = reader.open_case("c0");
  EXPECT_EQ(c0.header().id, "c0");
  EXPECT_DOUBLE_EQ(c0.header().truth.x_m, 0.4);
  EXPECT_DOUBLE_EQ(c0.header().truth.y_m, 0.7);
  EXPECT_DOUBLE_EQ(c0.header().truth.heading_rad, M_PI / 4);
  EXPECT_EQ(c0.header().truth.direction, Direction::kLeft);
  EXPECT_EQ(c0.header().environment["water"].as<std::string>(), "pool");
  EXPECT_DOUBLE_EQ(c0.header().environment["temperature_c"].as<double>(), 20.5);
  ASSERT_EQ(c0.frame_count(), 3u);
  EXPECT_EQ(c0.frame_time_s(1), 2.25);
  ASSERT_EQ(c0.acoustic().size(), 60u);
  for (int i = 0; i < 60; ++i) {
    EXPECT_EQ(c0.acoustic()[i].t_s, ping_time(i));
    EXPECT_EQ(c0.acoustic()[i].sensor, i % 4);
    if (i == 38) EXPECT_TRUE(std::isnan(c0.acoustic()[i].range_m));
    else EXPECT_EQ(c0.acoustic()[i].range_m, range_of_ping(i));
  }
  ASSERT_EQ(c0.pressure().size(), 30u);
  for (int j = 0; j < 30; ++j) {
    EXPECT_EQ(c0.pressure()[j].t_s, pressure_time(j));
    EXPECT_EQ(c0.pressure()[j].still, j < 10);
    ASSERT_EQ(c0.pressure()[j].p_abs_pa.size(), 9);
    for (int k = 0; k < 9; ++k) EXPECT_EQ(c0.pressure()[j].p_abs_pa[k], pressure_at(j, k));
  }
  EXPECT_TRUE(c0.truth_series().empty());
  EXPECT_FALSE(fs::exists(tmp.sub("cases/c0/truth.csv")));

  const CaseReader c1 = reader.open_case("c1");
  ASSERT_EQ(c1.truth_series().size(), 3u);
  EXPECT_EQ(c1.truth_series()[1].t_s, 2.0);
  EXPECT_EQ(c1.truth_series()[1].truth.x_m, 1.2);
  EXPECT_EQ(c1.truth_series()[1].truth.direction, Direction::kLeft);
  EXPECT_TRUE(c1.header().environment.IsNull());
  EXPECT_NE(read_text(tmp.sub("cases/c1/case.yaml")).find("truth_series:"), std::string::npos);
  EXPECT_EQ(reader.open_case("c2").header().truth.direction, Direction::kRight);
}

TEST(DatasetWriter, PngImagesAreLossless) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kPng);
  const CaseReader c0 = DatasetReader(tmp.str()).open_case("c0");
  for (std::size_t f = 0; f < 3; ++f) {
    const StereoImages s = c0.load_images(f);
    EXPECT_EQ(cv::norm(s.left, synthetic_image(static_cast<int>(f), true), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(s.right, synthetic_image(static_cast<int>(f), false), cv::NORM_INF), 0.0);
  }
}

TEST(DatasetWriter, JpegImagesAreClose) {
  TempDir tmp;
  write_small_dataset(tmp.str(), ImageFormat::kJpeg);
  EXPECT_TRUE(fs::exists(tmp.sub("cases/c1/camera/000001_right.jpg")));
  const CaseReader c1 = DatasetReader(tmp.str()).open_case("c1");
  const StereoImages s = c1.load_images(1);
  const cv::Mat want = synthetic_image(4, false);
  ASSERT_EQ(s.right.size(), want.size());
  ASSERT_EQ(s.right.type(), CV_8UC3);
  const double mean_abs = cv::norm(s.right, want, cv::NORM_L1) / static_cast<double>(want.total() * 3);
  EXPECT_LT(mean_abs, 4.0);
  EXPECT_GT(cv::norm(s.right, synthetic_image(4, true), cv::NORM_L1) / static_cast<double>(want.total() * 3), 20.0);
}

TEST(DatasetWriter, OutputIsByteDeterministic) {
  TempDir a, b;
  const std::string da = a.sub("ds"), db = b.sub("ds");
  write_small_dataset(da, ImageFormat::kJpeg);
  write_small_dataset(db, ImageFormat::kJpeg);
  const auto fa = all_files(da), fb = all_files(db);
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_EQ(fa.size(), 1u + 3u * 4u + 1u + 2u * (3 + 2 + 2));  // dataset.yaml, yaml+3 csv each, truth.csv, images
  for (const auto& [rel, bytes] : fa) {
    ASSERT_TRUE(fb.count(rel)) << rel;
    EXPECT_TRUE(bytes == fb.at(rel)) << rel << " differs";
  }
}

TEST(DatasetWriter, ParallelCasesMatchSequentialBytes) {
  TempDir a, b;
  write_small_dataset(a.str(), ImageFormat::kPng);
  {
    DatasetWriter w(b.str(), small_header(ImageFormat::kPng));
    std::thread t2([&] { write_c2(w); });
    std::thread t0([&] { write_c0(w); });
    std::thread t1([&] { write_c1(w); });
    t0.join();
    t1.join();
    t2.join();
    w.finish();
  }
  const auto fa = all_files(a.str()), fb = all_files(b.str());
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [rel, bytes] : fa) EXPECT_TRUE(fb.count(rel) && bytes == fb.at(rel)) << rel;
}

TEST(DatasetWriter, DroppedSinkLeavesNothingAndFinishNamesUncommittedCases) {
  TempDir tmp;
  DatasetWriter w(tmp.str(), small_header(ImageFormat::kPng));
  write_c0(w);
  {
    auto sink = w.begin_case({"c1", {}, YAML::Node()});
    sink->add_frame(0.0, synthetic_image(0, true), synthetic_image(0, false));
    sink->add_range(0.0, 1, 0.5);
    EXPECT_TRUE(fs::exists(tmp.sub("cases/c1.partial/camera/000000_left.png")));
  }  // dropped without commit
  EXPECT_FALSE(fs::exists(tmp.sub("cases/c1.partial")));
  EXPECT_FALSE(fs::exists(tmp.sub("cases/c1")));
  std::set<std::string> entries;
  for (const auto& e : fs::directory_iterator(tmp.sub("cases"))) entries.insert(e.path().filename().string());
  EXPECT_EQ(entries, (std::set<std::string>{"c0"}));
  try {
    w.finish();
    FAIL() << "finish() must throw";
  } catch (const DataError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("c1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("c2"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("c0"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(tmp.sub("dataset.yaml")));
  // A dropped case can be written again.
  write_c1(w);
  write_c2(w);
  w.finish();
  EXPECT_EQ(DatasetReader(tmp.str()).open_case("c1").frame_count(), 2u);
}

TEST(DatasetWriter, RejectsBadInput) {
  TempDir tmp;
  DatasetWriter w(tmp.str(), small_header(ImageFormat::kPng));
  EXPECT_THROW(w.begin_case({"zz", {}, YAML::Node()}), DataError);  // not in the header
  auto sink = w.begin_case({"c0", {}, YAML::Node()});
  EXPECT_THROW(w.begin_case({"c0", {}, YAML::Node()}), DataError);  // begun twice
  EXPECT_THROW(sink->add_range(0.0, 4, 1.0), DataError);            // the rig has 4 rangers
  EXPECT_THROW(sink->add_pressure(0.0, Eigen::VectorXd::Zero(8), false), DataError);
  sink->add_range(1.0, 0, 1.0);
  EXPECT_THROW(sink->add_range(0.5, 1, 1.0), DataError);  // time goes back
  EXPECT_THROW(sink->add_frame(0.0, cv::Mat(), cv::Mat()), DataError);
  DatasetHeader bad = small_header(ImageFormat::kJpeg);
  bad.jpeg_quality = 120;
  bad.cases = {"a", "a", "../x"};
  EXPECT_THROW(DatasetWriter(tmp.sub("bad"), bad), ConfigError);
}

TEST(DatasetReader, ReportsMissingAndMalformedHeader) {
  TempDir tmp;
  EXPECT_THROW(DatasetReader{tmp.str()}, DataError);
  write_text(tmp.sub("dataset.yaml"), "format: trifuse.dataset/1\nseed: -4\nbogus: 1\n");
  try {
    DatasetReader r(tmp.str());
    FAIL();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("dataset.yaml:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("seed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("dataset.yaml:3"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace trifuse::data
