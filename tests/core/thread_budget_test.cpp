// ThreadBudget: a scope grants threads and a label to its own thread only, nests, and restores
// what was there before.
#include "trifuse/core/thread_budget.hpp"

#include <thread>

#include <gtest/gtest.h>

namespace trifuse {
namespace {

TEST(ThreadBudget, OutsideAnyScopeEveryCoreAndNoLabel) {
  EXPECT_EQ(thread_budget(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(thread_work_label(), "");
  EXPECT_EQ(threads_or_budget(3), 3) << "an explicit option wins";
}

TEST(ThreadBudget, AScopeCoversItsThreadOnlyNestsAndRestores) {
  const int cores = thread_budget();
  {
    const ThreadBudgetScope outer(1, "paper: ");
    EXPECT_EQ(thread_budget(), 1);
    EXPECT_EQ(threads_or_budget(0), 1);
    EXPECT_EQ(thread_work_label(), "paper: ");
    int other_threads = 0;
    std::string other_label = "unset";
    std::thread([&] {
      other_threads = thread_budget();
      other_label = thread_work_label();
    }).join();
    EXPECT_EQ(other_threads, cores) << "another thread keeps every core";
    EXPECT_EQ(other_label, "");
    {
      const ThreadBudgetScope inner(3, "inner: ");
      EXPECT_EQ(thread_budget(), 3);
      EXPECT_EQ(thread_work_label(), "inner: ");
    }
    EXPECT_EQ(thread_budget(), 1);
    EXPECT_EQ(thread_work_label(), "paper: ");
  }
  EXPECT_EQ(thread_budget(), cores);
  EXPECT_EQ(thread_work_label(), "");
}

TEST(ThreadBudget, ABudgetBelowOneIsOne) {
  const ThreadBudgetScope scope(0, "");
  EXPECT_EQ(thread_budget(), 1);
}

}  // namespace
}  // namespace trifuse
