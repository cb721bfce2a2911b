// FitMemo: an estimator configured like one fitted before on the same data is cloned from it,
// and anything else (other options, other data, no content key, no clone) is fitted.
#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "trifuse/core/fit_memo.hpp"

namespace trifuse {
namespace {

// Remembers what it was fitted on; every instance counts the fits of its lineage.
class Counting : public Estimator {
 public:
  explicit Counting(bool clonable = true) : clonable_(clonable) {}
  std::string name() const override { return "counting"; }
  Modalities required() const override { return {}; }
  void fit(const LabelledSource& s) override {
    ++fits;
    fitted_on = s.size();
  }
  std::unique_ptr<Estimator> clone() const override {
    return clonable_ ? std::make_unique<Counting>(*this) : nullptr;
  }
  int fits = 0;
  std::size_t fitted_on = 0;

 protected:
  Estimate estimate_impl(const Observation&) override { return Estimate::invalid("nothing"); }

 private:
  bool clonable_;
};

class Source : public LabelledSource {
 public:
  Source(std::size_t n, std::string key) : n_(n), key_(std::move(key)) {}
  std::size_t size() const override { return n_; }
  void for_each(const Visitor&) const override {}
  std::string content_key() const override { return key_; }

 private:
  std::size_t n_;
  std::string key_;
};

int fits_of(const std::unique_ptr<Estimator>& e) { return dynamic_cast<const Counting&>(*e).fits; }

TEST(FitMemo, TheSameConfigurationOnTheSameDataIsClonedNotFitted) {
  FitMemo memo;
  const YAML::Node node = YAML::Load("{type: counting, gain: 2}");
  std::unique_ptr<Estimator> a = std::make_unique<Counting>(), b = std::make_unique<Counting>();
  memo.fit(a, node, Source(7, "data-1"));
  memo.fit(b, YAML::Load("{type: counting, gain: 2}"), Source(7, "data-1"));
  EXPECT_EQ(fits_of(a), 1);
  EXPECT_EQ(fits_of(b), 1) << "b is a clone of a's fit, not a second fit";
  EXPECT_EQ(dynamic_cast<const Counting&>(*b).fitted_on, 7u);
  EXPECT_NE(a.get(), b.get());
  EXPECT_EQ(memo.reused(), 1);
}

// A fit that stays inside fit() until released, counting every fit of any instance.
class Held : public Estimator {
 public:
  Held(std::atomic<int>& fits, std::promise<void>* entered, std::shared_future<void> release)
      : fits_(fits), entered_(entered), release_(std::move(release)) {}
  std::string name() const override { return "held"; }
  Modalities required() const override { return {}; }
  void fit(const LabelledSource&) override {
    ++fits_;
    if (entered_) entered_->set_value();
    release_.wait();
  }
  std::unique_ptr<Estimator> clone() const override { return std::make_unique<Held>(fits_, nullptr, release_); }

 protected:
  Estimate estimate_impl(const Observation&) override { return Estimate::invalid("nothing"); }

 private:
  std::atomic<int>& fits_;
  std::promise<void>* entered_;
  std::shared_future<void> release_;
};

// Fits side by side (the bench's parallel_fits): a second fit of a configuration that is being
// fitted on another thread waits for it and takes a clone; the configuration is fitted once.
TEST(FitMemo, AFitUnderWayOnAnotherThreadIsAwaitedNotRepeated) {
  FitMemo memo;
  const YAML::Node node = YAML::Load("{type: held}");
  std::atomic<int> fits{0};
  std::promise<void> entered, release;
  const std::shared_future<void> released = release.get_future().share();
  std::unique_ptr<Estimator> a = std::make_unique<Held>(fits, &entered, released);
  std::unique_ptr<Estimator> b = std::make_unique<Held>(fits, nullptr, released);
  std::thread first([&] { memo.fit(a, node, Source(5, "data")); });
  entered.get_future().wait();  // a is inside its fit
  std::thread second([&] { memo.fit(b, node, Source(5, "data")); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // time for b to reach the memo
  release.set_value();
  first.join();
  second.join();
  EXPECT_EQ(fits.load(), 1) << "b waited for a's fit and cloned it";
  EXPECT_EQ(memo.reused(), 1);
}

TEST(FitMemo, OtherOptionsOrOtherDataAreFitted) {
  FitMemo memo;
  std::unique_ptr<Estimator> a = std::make_unique<Counting>(), b = std::make_unique<Counting>(),
                             c = std::make_unique<Counting>();
  memo.fit(a, YAML::Load("{type: counting, gain: 2}"), Source(7, "data-1"));
  memo.fit(b, YAML::Load("{type: counting, gain: 3}"), Source(7, "data-1"));
  memo.fit(c, YAML::Load("{type: counting, gain: 2}"), Source(5, "data-2"));
  EXPECT_EQ(memo.reused(), 0);
  EXPECT_EQ(dynamic_cast<const Counting&>(*c).fitted_on, 5u);
}

TEST(FitMemo, NoContentKeyOrNoCloneMeansAFit) {
  FitMemo memo;
  const YAML::Node node = YAML::Load("{type: counting}");
  std::unique_ptr<Estimator> a = std::make_unique<Counting>(), b = std::make_unique<Counting>();
  memo.fit(a, node, Source(3, ""));
  memo.fit(b, node, Source(3, ""));
  EXPECT_EQ(memo.reused(), 0);
  std::unique_ptr<Estimator> c = std::make_unique<Counting>(false), d = std::make_unique<Counting>(false);
  memo.fit(c, node, Source(3, "k"));
  memo.fit(d, node, Source(3, "k"));
  EXPECT_EQ(memo.reused(), 0);
  EXPECT_EQ(fits_of(d), 1);
}

}  // namespace
}  // namespace trifuse
