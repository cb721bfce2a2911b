#include "trifuse/eval/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "trifuse/core/error.hpp"
#include "trifuse/sim/random.hpp"

namespace trifuse::eval {

std::size_t Split::train_count() const {
  std::size_t n = 0;
  for (const auto& c : train) n += c.frames.size();
  return n;
}

std::size_t Split::test_count() const {
  std::size_t n = 0;
  for (const auto& c : test) n += c.frames.size();
  return n;
}

namespace {

// An even subsample of `frames` (kept in order) of at most `max` frames; all when max <= 0.
std::vector<std::size_t> subsample(const std::vector<std::size_t>& frames, int max) {
  if (max <= 0 || frames.size() <= static_cast<std::size_t>(max)) return frames;
  std::vector<std::size_t> out;
  for (int i = 0; i < max; ++i)
    out.push_back(frames[static_cast<std::size_t>(std::floor((i + 0.5) * frames.size() / max))]);
  return out;
}

// The paper's split: per case, a seeded shuffle of its frames, the first share for training.
Split random_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases, std::uint64_t seed) {
  Split s;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::vector<std::size_t> idx(cases[c].frame_count());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    sim::Rng rng = sim::Rng::stream(seed, c, sim::Stream::kCase);
    for (std::size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[rng.next_u64() % i]);  // Fisher-Yates
    const auto n_train = static_cast<std::size_t>(std::lround(spec.train_fraction * static_cast<double>(idx.size())));
    std::vector<std::size_t> train(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(n_train));
    std::vector<std::size_t> test(idx.begin() + static_cast<std::ptrdiff_t>(n_train), idx.end());
    std::sort(train.begin(), train.end());
    std::sort(test.begin(), test.end());
    if (!train.empty()) s.train.push_back({c, train});
    if (!test.empty()) s.test.push_back({c, subsample(test, spec.max_test_frames_per_case)});
  }
  return s;
}

// One test block at the end of each case; training frames end a full window plus the guard
// before the first test window starts, so that no raw sample is shared.
Split blocked_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases, double window_s) {
  Split s;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto& cr = cases[c];
    const std::size_t n = cr.frame_count();
    const auto n_test = static_cast<std::size_t>(std::lround((1.0 - spec.train_fraction) * static_cast<double>(n)));
    if (n_test == 0 || n_test >= n) continue;
    const std::size_t first_test = n - n_test;
    const double t_limit = cr.frame_time_s(first_test) - window_s - spec.guard_s;
    std::vector<std::size_t> train;
    for (std::size_t f = 0; f < first_test; ++f)
      if (cr.frame_time_s(f) <= t_limit) train.push_back(f);
    const double span = cr.frame_time_s(n - 1) - cr.frame_time_s(0);
    if (train.size() * 2 < first_test)
      throw ConfigError({"protocol paper_blocked: case " + cr.id() + " has " + format_number(span) +
                         " s of frames, but its guard gap (one " + format_number(window_s) + " s pressure window + " +
                         format_number(spec.guard_s) + " s) leaves only " + std::to_string(train.size()) + " of " +
                         std::to_string(first_test) +
                         " training frames; use a profile with >= 90 s of frames per case (e.g. configs/sim/paper.yaml)"});
    std::vector<std::size_t> test;
    for (std::size_t f = first_test; f < n; ++f) test.push_back(f);
    s.train.push_back({c, train});
    s.test.push_back({c, subsample(test, spec.max_test_frames_per_case)});
  }
  return s;
}

// Which cases sit at a location the unseen_locations pattern holds out (a diagonal of the grid).
std::vector<bool> held_out_locations(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases) {
  const auto loc = location_indices(cases);
  std::vector<bool> out(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c)
    out[c] = (loc[c].first + loc[c].second) % spec.holdout_period == spec.holdout_phase;
  return out;
}

Split unseen_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases) {
  const auto held_out = held_out_locations(spec, cases);
  Split s;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::vector<std::size_t> all(cases[c].frame_count());
    std::iota(all.begin(), all.end(), std::size_t{0});
    if (all.empty()) continue;
    if (held_out[c])
      s.test.push_back({c, subsample(all, spec.max_test_frames_per_case)});
    else
      s.train.push_back({c, all});
  }
  if (s.train.empty() || s.test.empty())
    throw ConfigError({"protocol unseen_locations: the pattern (period " + std::to_string(spec.holdout_period) +
                       ", phase " + std::to_string(spec.holdout_phase) + ") leaves " +
                       (s.train.empty() ? "no training" : "no test") + " location in this dataset"});
  return s;
}

}  // namespace

Split make_cross_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& train_cases,
                       const std::vector<data::CaseReader>& test_cases, std::uint64_t seed, bool one_dataset) {
  Split s;
  auto all_frames = [](const data::CaseReader& c) {
    std::vector<std::size_t> f(c.frame_count());
    std::iota(f.begin(), f.end(), std::size_t{0});
    return f;
  };
  if (spec.type != "faults") {
    std::vector<bool> tested(test_cases.size(), true);
    if (spec.test_locations == "held_out") tested = held_out_locations(spec, test_cases);
    if (one_dataset && spec.test_locations != "held_out")
      throw ConfigError({"protocol " + spec.result_name() +
                         ": fitting and testing on one dataset needs test_locations: held_out"});
    for (std::size_t c = 0; c < train_cases.size(); ++c)
      if (train_cases[c].frame_count() && !(one_dataset && tested[c])) s.train.push_back({c, all_frames(train_cases[c])});
    if (s.train.empty())
      throw ConfigError({"protocol " + spec.result_name() + ": the pattern leaves no location of the dataset to fit on"});
    for (std::size_t c = 0; c < test_cases.size(); ++c)
      if (tested[c] && test_cases[c].frame_count())
        s.test.push_back({c, subsample(all_frames(test_cases[c]), spec.max_test_frames_per_case)});
    if (s.test.empty())
      throw ConfigError({"protocol " + spec.result_name() + ": no case of the test dataset is held out by the pattern (period " +
                         std::to_string(spec.holdout_period) + ", phase " + std::to_string(spec.holdout_phase) + ")"});
    return s;
  }
  // faults: the paper's split on the clean data; each test side moves to its faulty twin.
  const Split clean = random_split(spec, train_cases, seed);
  s.train = clean.train;
  for (const auto& t : clean.test) {
    const std::string& id = train_cases[t.case_index].id();
    std::size_t twin = test_cases.size();
    for (std::size_t j = 0; j < test_cases.size(); ++j)
      if (test_cases[j].id() == id) twin = j;
    if (twin == test_cases.size() || test_cases[twin].frame_count() != train_cases[t.case_index].frame_count())
      throw ConfigError({"protocol faults: test dataset has no case " + id + " with " +
                         std::to_string(train_cases[t.case_index].frame_count()) +
                         " frames; the faulty data must be the clean data's cases with faults injected"});
    s.test.push_back({twin, t.frames});
  }
  return s;
}

std::vector<std::pair<int, int>> location_indices(const std::vector<data::CaseReader>& cases) {
  std::map<long, int> xs, ys;
  auto cm = [](double v) { return std::lround(v * 100.0); };
  for (const auto& c : cases) {
    xs[cm(c.header().truth.x_m)] = 0;
    ys[cm(c.header().truth.y_m)] = 0;
  }
  int i = 0;
  for (auto& kv : xs) kv.second = i++;
  i = 0;
  for (auto& kv : ys) kv.second = i++;
  std::vector<std::pair<int, int>> out;
  for (const auto& c : cases) out.emplace_back(xs[cm(c.header().truth.x_m)], ys[cm(c.header().truth.y_m)]);
  return out;
}

Split make_split(const ProtocolSpec& spec, const std::vector<data::CaseReader>& cases, std::uint64_t seed,
                 double pressure_window_s) {
  if (spec.type == "unseen_locations") return unseen_split(spec, cases);
  if (spec.split == "blocked") return blocked_split(spec, cases, pressure_window_s);
  return random_split(spec, cases, seed);
}

}  // namespace trifuse::eval
