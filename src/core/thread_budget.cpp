#include "trifuse/core/thread_budget.hpp"

#include <algorithm>
#include <thread>
#include <utility>

namespace trifuse {

namespace {
thread_local int t_threads = 0;  // 0: no scope
thread_local std::string t_label;
}  // namespace

int thread_budget() {
  if (t_threads > 0) return t_threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int threads_or_budget(int requested) { return requested > 0 ? requested : thread_budget(); }

const std::string& thread_work_label() { return t_label; }

ThreadBudgetScope::ThreadBudgetScope(int threads, std::string label)
    : previous_threads_(t_threads), previous_label_(std::move(t_label)) {
  t_threads = std::max(1, threads);
  t_label = std::move(label);
}

ThreadBudgetScope::~ThreadBudgetScope() {
  t_threads = previous_threads_;
  t_label = std::move(previous_label_);
}

}  // namespace trifuse
