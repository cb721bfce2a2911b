// BatchLoader: shuffled mini-batches of a SampleCache, assembled ahead by worker threads.
#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "trifuse/core/splitmix.hpp"
#include "trifuse/learned/sample_cache.hpp"

namespace trifuse::learned {

struct BatchLoader::State {
  std::vector<std::size_t> order;
  std::size_t batches = 0;
  std::mutex m;
  std::condition_variable cv;
  std::map<std::size_t, BatchBuffers> ready;
  std::size_t next_to_take = 0, next_to_make = 0;
  bool stop = false;
  std::vector<std::thread> threads;
};

namespace {
std::vector<std::size_t> all_samples(const SampleCache& cache) {
  std::vector<std::size_t> o(cache.size());
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
  return o;
}
}  // namespace

BatchLoader::BatchLoader(const SampleCache& cache, std::size_t batch_size, bool shuffle, std::uint64_t seed,
                         int workers)
    : BatchLoader(cache, all_samples(cache), batch_size, shuffle, seed, workers) {}

BatchLoader::BatchLoader(const SampleCache& cache, std::vector<std::size_t> subset, std::size_t batch_size,
                         bool shuffle, std::uint64_t seed, int workers)
    : cache_(cache), subset_(std::move(subset)), batch_size_(std::max<std::size_t>(batch_size, 1)),
      shuffle_(shuffle), seed_(seed), workers_(std::max(workers, 0)) {
  for (std::size_t i : subset_)
    if (i >= cache_.size()) throw std::out_of_range("BatchLoader: sample index beyond the cache");
}

BatchLoader::~BatchLoader() { stop(); }

std::size_t BatchLoader::batches_per_epoch() const {
  const std::size_t n = subset_.size(), full = n / batch_size_, rest = n % batch_size_;
  // Training (shuffled): a last batch of one sample is dropped, BatchNorm cannot train on one.
  return full + (rest > 1 || (rest == 1 && (!shuffle_ || batch_size_ == 1)) ? 1 : 0);
}

std::vector<std::size_t> BatchLoader::order(std::uint64_t epoch) const {
  std::vector<std::size_t> o = subset_;
  if (!shuffle_) return o;
  std::uint64_t state = splitmix64(splitmix64(seed_) ^ splitmix64(epoch + 1));
  for (std::size_t i = o.size(); i > 1; --i) {
    state = splitmix64(state);
    // 53 random bits as a uniform in [0, 1), scaled to [0, i): bias below 2^-20 for any cache size.
    const double u = static_cast<double>(state >> 11) * 0x1.0p-53;
    const auto j = std::min(static_cast<std::size_t>(u * static_cast<double>(i)), i - 1);
    std::swap(o[i - 1], o[j]);
  }
  return o;
}

namespace {

BatchBuffers assemble(const SampleCache& cache, const std::vector<std::size_t>& order, std::size_t first,
                      std::size_t count) {
  BatchBuffers b;
  b.size = count;
  const SampleLayout& l = cache.layout();
  b.image.resize(count * cache.image_floats());
  b.pressure.resize(count * l.pressure_values);
  b.ranges.resize(count * l.range_values);
  b.target.resize(3 * count);
  b.indices.assign(order.begin() + static_cast<std::ptrdiff_t>(first),
                   order.begin() + static_cast<std::ptrdiff_t>(first + count));
  for (std::size_t s = 0; s < count; ++s)
    cache.copy_to(b.indices[s], s, b.image.data(), b.pressure.data(), b.ranges.data(), b.target.data());
  return b;
}

}  // namespace

void BatchLoader::stop() {
  if (!state_) return;
  {
    std::lock_guard<std::mutex> lock(state_->m);
    state_->stop = true;
  }
  state_->cv.notify_all();
  for (auto& t : state_->threads) t.join();
  state_.reset();
}

void BatchLoader::start_epoch(std::uint64_t epoch) {
  stop();
  state_ = std::make_unique<State>();
  state_->order = order(epoch);
  state_->batches = batches_per_epoch();
  const std::size_t depth = static_cast<std::size_t>(workers_) + 1;  // batches assembled ahead
  State* st = state_.get();
  for (int t = 0; t < workers_; ++t) {
    st->threads.emplace_back([this, st, depth] {
      for (;;) {
        std::size_t k = 0;
        {
          std::unique_lock<std::mutex> lock(st->m);
          st->cv.wait(lock, [&] {
            return st->stop || st->next_to_make >= st->batches || st->next_to_make < st->next_to_take + depth;
          });
          if (st->stop || st->next_to_make >= st->batches) return;
          k = st->next_to_make++;
        }
        const std::size_t first = k * batch_size_;
        BatchBuffers b = assemble(cache_, st->order, first, std::min(batch_size_, st->order.size() - first));
        {
          std::lock_guard<std::mutex> lock(st->m);
          st->ready.emplace(k, std::move(b));
        }
        st->cv.notify_all();
      }
    });
  }
}

bool BatchLoader::next(BatchBuffers& out) {
  if (!state_) start_epoch(0);
  State* st = state_.get();
  std::unique_lock<std::mutex> lock(st->m);
  if (st->next_to_take >= st->batches) return false;
  const std::size_t k = st->next_to_take;
  if (workers_ == 0) {
    lock.unlock();
    const std::size_t first = k * batch_size_;
    out = assemble(cache_, st->order, first, std::min(batch_size_, st->order.size() - first));
    ++st->next_to_take;
    return true;
  }
  st->cv.wait(lock, [&] { return st->ready.count(k) > 0; });
  out = std::move(st->ready.at(k));
  st->ready.erase(k);
  ++st->next_to_take;
  lock.unlock();
  st->cv.notify_all();
  return true;
}

}  // namespace trifuse::learned
