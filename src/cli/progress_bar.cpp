#include "progress_bar.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace trifuse::cli {

namespace {
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
constexpr int kBarWidth = 30;

std::string seconds_text(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof(buf), "%.1f s", s);
  else std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return buf;
}
}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(::isatty(::fileno(stderr)) == 1), start_(Clock::now()),
      last_draw_(start_ - kRedrawInterval) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_) draw_locked(false);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::tick(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  done_ += n;
  if (tty_ && Clock::now() - last_draw_ >= kRedrawInterval) draw_locked(false);
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw_locked(true);
}

std::size_t ProgressBar::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

void ProgressBar::draw_locked(bool final) {
  last_draw_ = Clock::now();
  const double elapsed = std::chrono::duration<double>(last_draw_ - start_).count();
  const double fraction = total_ == 0 ? 1.0 : std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_));
  std::string line = label_ + " ";
  if (tty_) {
    const int filled = static_cast<int>(fraction * kBarWidth + 0.5);
    line += "[" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kBarWidth - filled), '.') + "] ";
  }
  char counts[96];
  std::snprintf(counts, sizeof(counts), "%zu/%zu (%3.0f%%) ", done_, total_, 100.0 * fraction);
  line += counts;
  line += seconds_text(elapsed);
  if (!final && done_ > 0 && done_ < total_)
    line += ", eta " + seconds_text(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
  } else if (final) {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

eval::BenchProgress stage_progress_bars(std::unique_ptr<ProgressBar>& bar) {
  eval::BenchProgress progress;
  progress.begin = [&bar](const std::string& label, std::size_t total) {
    bar = std::make_unique<ProgressBar>(label, total);
  };
  progress.tick = [&bar](std::size_t n) {
    if (bar) bar->tick(n);
  };
  progress.end = [&bar]() {
    if (bar) bar->finish();
    bar.reset();
  };
  return progress;
}

}  // namespace trifuse::cli
