// Protocols on a small simulated dataset: the paper's random split, the blocked split's
// refusal on short records, unseen locations.
#include <gtest/gtest.h>

#include <set>

#include "eval_fixtures.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/eval/protocol.hpp"

namespace trifuse::eval {
namespace {

std::vector<data::CaseReader> open_all(const data::DatasetReader& r) {
  std::vector<data::CaseReader> cases;
  for (const auto& id : r.case_ids()) cases.push_back(r.open_case(id));
  return cases;
}

TEST(Protocol, RandomSplitIsDisjointCompleteAndSeeded) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const auto cases = open_all(reader);
  ProtocolSpec spec;
  spec.train_fraction = 0.75;
  const Split a = make_split(spec, cases, 5, 32.0);
  ASSERT_EQ(a.train.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::set<std::size_t> all(a.train[i].frames.begin(), a.train[i].frames.end());
    for (std::size_t f : a.test[i].frames) EXPECT_TRUE(all.insert(f).second) << "frame in both sides";
    EXPECT_EQ(all.size(), cases[i].frame_count());
    EXPECT_EQ(a.train[i].frames.size(), 3u);  // 4 frames, 3:1
  }
  const Split b = make_split(spec, cases, 5, 32.0);
  const Split c = make_split(spec, cases, 6, 32.0);
  bool differs = false;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(a.test[i].frames, b.test[i].frames);
    differs = differs || a.test[i].frames != c.test[i].frames;
  }
  EXPECT_TRUE(differs) << "another seed must draw another split";
}

TEST(Protocol, BlockedSplitRefusesRecordsTooShortForItsGuardGap) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const auto cases = open_all(reader);
  ProtocolSpec spec;
  spec.split = "blocked";
  try {
    make_split(spec, cases, 1, 32.0);
    FAIL() << "a 1 s record cannot hold a 64 s guard";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("guard gap"), std::string::npos) << e.what();
  }
  // Without a guard and a zero-length window the same data splits into one block per case.
  spec.guard_s = 0.0;
  const Split s = make_split(spec, cases, 1, 0.0);
  ASSERT_EQ(s.test.size(), cases.size());
  EXPECT_EQ(s.test[0].frames, (std::vector<std::size_t>{3}));
}

TEST(Protocol, UnseenLocationsHoldOutWholeLocations) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const auto cases = open_all(reader);
  ProtocolSpec spec;
  spec.type = "unseen_locations";
  const Split s = make_split(spec, cases, 1, 32.0);
  std::set<std::pair<long, long>> train_locs, test_locs;
  auto loc = [&](std::size_t c) {
    return std::make_pair(std::lround(cases[c].header().truth.x_m * 100), std::lround(cases[c].header().truth.y_m * 100));
  };
  for (const auto& c : s.train) train_locs.insert(loc(c.case_index));
  for (const auto& c : s.test) test_locs.insert(loc(c.case_index));
  for (const auto& l : test_locs) EXPECT_EQ(train_locs.count(l), 0u) << "a test location was also trained on";
  // 3 x 2 grid, (ix + iy) % 3 == 0: (0,0) and (2,1) are held out, with all three actions.
  EXPECT_EQ(test_locs.size(), 2u);
  EXPECT_EQ(s.test.size(), 6u);
  EXPECT_EQ(s.train.size(), 12u);
  spec.holdout_period = 7;
  spec.holdout_phase = 6;
  EXPECT_THROW(make_split(spec, cases, 1, 32.0), ConfigError);  // leaves no test location
}

// offgrid with test_locations: held_out trains on every case of one dataset and tests exactly the
// cases unseen_locations holds out of the other, so the two protocols' scores compare.
TEST(Protocol, CrossDatasetHeldOutTestsTheCasesUnseenLocationsHoldsOut) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const auto cases = open_all(reader);
  ProtocolSpec unseen;
  unseen.type = "unseen_locations";
  const Split u = make_split(unseen, cases, 1, 32.0);
  ProtocolSpec cross;
  cross.type = "offgrid";
  cross.test_dataset = "grid";
  cross.test_locations = "held_out";
  EXPECT_TRUE(cross.validate().empty());
  const Split s = make_cross_split(cross, cases, cases, 1);
  EXPECT_EQ(s.train.size(), cases.size());
  ASSERT_EQ(s.test.size(), u.test.size());
  for (std::size_t i = 0; i < s.test.size(); ++i) {
    EXPECT_EQ(s.test[i].case_index, u.test[i].case_index);
    EXPECT_EQ(s.test[i].frames, u.test[i].frames);
  }
  cross.test_locations = "all";
  EXPECT_EQ(make_cross_split(cross, cases, cases, 1).test.size(), cases.size());
  cross.test_locations = "some";
  EXPECT_FALSE(cross.validate().empty());
  ProtocolSpec paper;
  paper.test_locations = "held_out";
  EXPECT_FALSE(paper.validate().empty()) << "held_out is for the cross-dataset protocols";
}

// Moving leaders trained on other moving leaders: a trajectory protocol whose two datasets are
// one tests the held-out locations and fits on every other case, never on a tested one.
TEST(Protocol, OneDatasetFitsOnTheLocationsItDoesNotTest) {
  const data::DatasetReader reader(testing::small_dataset_dir());
  const auto cases = open_all(reader);
  ProtocolSpec unseen;
  unseen.type = "unseen_locations";
  const Split u = make_split(unseen, cases, 1, 32.0);
  ProtocolSpec traj;
  traj.type = "trajectory";
  traj.dataset = traj.test_dataset = "moving";
  traj.test_locations = "held_out";
  EXPECT_TRUE(traj.validate().empty());
  const Split s = make_cross_split(traj, cases, cases, 1, true);
  ASSERT_EQ(s.test.size(), u.test.size());
  ASSERT_EQ(s.train.size(), u.train.size());
  for (std::size_t i = 0; i < s.test.size(); ++i) EXPECT_EQ(s.test[i].case_index, u.test[i].case_index);
  std::set<std::size_t> tested;
  for (const auto& t : s.test) tested.insert(t.case_index);
  for (const auto& t : s.train) {
    EXPECT_EQ(tested.count(t.case_index), 0u) << "case " << t.case_index << " is fitted on and tested";
    EXPECT_EQ(t.frames.size(), cases[t.case_index].frame_count());
  }
  traj.test_locations = "all";
  EXPECT_THROW(make_cross_split(traj, cases, cases, 1, true), ConfigError);
}

}  // namespace
}  // namespace trifuse::eval
