// ThreadBudget: what the work running on one thread may use when the harness runs several fits
// side by side (trifuse bench's `parallel_fits`): how many threads (a LibTorch training's
// intra-op threads, a loader's workers) and a label its log lines carry, so that two trainings'
// epochs can be told apart. Outside any scope: every core, no label.
//
// The budget is thread-local: a ThreadBudgetScope on the thread that fits covers everything that
// fit does on that thread, and nothing on any other.
#pragma once

#include <string>

namespace trifuse {

/// Threads the work on this thread may use: the innermost scope's, else the machine's cores.
int thread_budget();
/// `requested` when it is > 0 (an explicit option wins), else thread_budget().
int threads_or_budget(int requested);
/// The innermost scope's label ("" outside any), e.g. "unseen_locations/trimodal_net: ".
const std::string& thread_work_label();

/// Grants `threads` (>= 1) and `label` to the work on the calling thread until it is destroyed.
class ThreadBudgetScope {
 public:
  ThreadBudgetScope(int threads, std::string label);
  ~ThreadBudgetScope();
  ThreadBudgetScope(const ThreadBudgetScope&) = delete;
  ThreadBudgetScope& operator=(const ThreadBudgetScope&) = delete;

 private:
  int previous_threads_;
  std::string previous_label_;
};

}  // namespace trifuse
