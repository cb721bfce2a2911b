// Thread safety as docs/reliability.md states it: for every registered estimator type, two
// clone()d instances estimating on two threads at once, reading their observations through one
// shared DatasetReader, give exactly the estimates that one instance gives in sequence.
#include <gtest/gtest.h>

#include <thread>

#include "eval_fixtures.hpp"
#include "registered_estimators.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/dataset_source.hpp"

namespace trifuse::eval {
namespace {

struct Answer {
  bool valid = false;
  InvalidReason reason = InvalidReason::kNone;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::array<double, 3> direction_prob{};
};

// Every frame of every case, in order, as one sequence per case (reset between cases).
std::vector<Answer> run_all(Estimator& e, const data::DatasetReader& reader) {
  std::vector<Answer> out;
  for (const auto& id : reader.case_ids()) {
    const auto c = reader.open_case(id);
    e.reset();
    for (std::size_t f = 0; f < c.frame_count(); ++f) {
      const Estimate est = e.estimate(c.observation(f));
      out.push_back({est.valid, est.reason, est.valid ? est.position_world_m : Eigen::Vector2d::Zero(),
                     est.direction_prob});
    }
  }
  return out;
}

class EstimatorThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(EstimatorThreads, ClonesOnTwoThreadsAgreeWithOneInSequence) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  auto e = testing::make_registered(GetParam(), reader.header().rig);
  const std::vector<std::string> ids = reader.case_ids();
  e->fit(data::DatasetSource(reader, ids, std::vector<std::vector<std::size_t>>(ids.size(), {0, 1})));
  auto a = e->clone();
  auto b = e->clone();
  if (!a || !b) GTEST_SKIP() << GetParam() << " cannot be cloned; the harness builds one per worker";
  const std::vector<Answer> sequential = run_all(*e, reader);

  std::vector<Answer> on_a, on_b;
  std::thread ta([&] { on_a = run_all(*a, reader); });
  std::thread tb([&] { on_b = run_all(*b, reader); });
  ta.join();
  tb.join();

  ASSERT_EQ(on_a.size(), sequential.size());
  ASSERT_EQ(on_b.size(), sequential.size());
  std::size_t valid = 0;
  for (std::size_t i = 0; i < sequential.size(); ++i) {
    for (const auto* got : {&on_a[i], &on_b[i]}) {
      EXPECT_EQ(got->valid, sequential[i].valid) << GetParam() << " observation " << i;
      EXPECT_EQ(got->reason, sequential[i].reason) << GetParam() << " observation " << i;
      EXPECT_EQ(got->position, sequential[i].position) << GetParam() << " observation " << i;
      EXPECT_EQ(got->direction_prob, sequential[i].direction_prob) << GetParam() << " observation " << i;
    }
    valid += sequential[i].valid ? 1 : 0;
  }
  RecordProperty("valid", static_cast<int>(valid));
}

// The registry after registration: two threads building every type at once get what one does.
TEST(EstimatorRegistryThreads, BuildsEveryTypeFromTwoThreadsAtOnce) {
  const SensorRig rig = SensorRig::paper_default();
  const auto types = testing::registered_types();
  auto build_all = [&](std::vector<std::string>& names) {
    for (const auto& t : types) names.push_back(testing::make_registered(t, rig)->name());
  };
  std::vector<std::string> sequential, a, b;
  build_all(sequential);
  std::thread ta([&] { build_all(a); });
  std::thread tb([&] { build_all(b); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, sequential);
  EXPECT_EQ(b, sequential);
  EXPECT_EQ(sequential.size(), types.size());
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, EstimatorThreads, ::testing::ValuesIn(testing::registered_types()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EstimatorThreads);

}  // namespace
}  // namespace trifuse::eval
