#include "trifuse/learned/sample_cache.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::learned {

namespace {

constexpr char kMagic[8] = {'T', 'F', 'S', 'C', 'A', 'C', 'H', '1'};

/// Runs `work(i)` for i in [0, n) on `workers` threads (inline for one); rethrows the first error.
template <class F>
void parallel_for(std::size_t n, int workers, const F& work) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto loop = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        work(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < workers; ++t) threads.emplace_back(loop);
  loop();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

template <class T>
void write_pod(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool read_pod(std::istream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof(T)));
}
template <class T>
void write_vec(std::ostream& out, const std::vector<T>& v) {
  write_pod(out, static_cast<std::uint64_t>(v.size()));
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
bool read_vec(std::istream& in, std::vector<T>& v, std::uint64_t expected) {
  std::uint64_t n = 0;
  if (!read_pod(in, n) || n != expected) return false;
  v.resize(n);
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))));
}
void write_string(std::ostream& out, const std::string& s) {
  write_pod(out, static_cast<std::uint64_t>(s.size()));
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}
bool read_string(std::istream& in, std::string& s) {
  std::uint64_t n = 0;
  if (!read_pod(in, n) || n > (1u << 20)) return false;
  s.resize(n);
  return static_cast<bool>(in.read(s.data(), static_cast<std::streamsize>(n)));
}

/// One observation waiting for a worker.
struct Pending {
  std::size_t index;
  Observation obs;
  GroundTruth truth;
};

}  // namespace

void SampleCache::resize(std::size_t n) {
  rgb_.assign(n * layout_.rgb_bytes, 0);
  heatmap_.assign(n * layout_.heatmap_bytes, 0);
  pressure_.assign(n * layout_.pressure_values, 0.0f);
  range_features_.assign(n * layout_.range_values, 0.0f);
  targets_.assign(3 * n, 0.0f);
  ranges_used_.assign(n * rangers_, std::numeric_limits<float>::quiet_NaN());
  case_index_.assign(n, 0);
}

void SampleCache::put(std::size_t i, const PreprocessedSample& s) {
  std::copy(s.rgb.begin(), s.rgb.end(), rgb_.begin() + static_cast<std::ptrdiff_t>(i * layout_.rgb_bytes));
  std::copy(s.pressure.begin(), s.pressure.end(),
            pressure_.begin() + static_cast<std::ptrdiff_t>(i * layout_.pressure_values));
  std::copy(s.target.begin(), s.target.end(), targets_.begin() + static_cast<std::ptrdiff_t>(3 * i));
}

SampleCache SampleCache::build(const LabelledSource& source, const SamplePreprocessor& pre, int workers) {
  SampleCache cache;
  cache.layout_ = pre.layout();
  cache.rangers_ = pre.oafm().rangers();
  const std::size_t n = source.size();
  cache.resize(n);
  std::vector<Eigen::VectorXd> measured(n);

  // Pass over the source (the only JPEG decoding): the visitor hands observations to workers.
  std::deque<Pending> queue;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  const std::size_t depth = 2 * static_cast<std::size_t>(std::max(workers, 1));
  const auto worker = [&] {
    PreprocessedSample s;
    for (;;) {
      Pending p;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return !queue.empty() || done; });
        if (queue.empty()) return;
        p = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      try {
        pre.preprocess_sensors(p.obs, s);
        s.target = network_target(p.truth);
        cache.put(p.index, s);
        measured[p.index] = pre.measured_ranges(p.obs);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(workers, 1); ++t) threads.emplace_back(worker);
  std::map<std::string, std::uint32_t> case_of_id;
  std::size_t index = 0;
  try {
    source.for_each([&](const Observation& obs, const GroundTruth& truth) {
      if (index >= n) throw ModelError("sample cache: the source delivered more than its size()");
      auto [it, fresh] = case_of_id.emplace(obs.source, static_cast<std::uint32_t>(cache.case_ids_.size()));
      if (fresh) cache.case_ids_.push_back(obs.source);
      cache.case_index_[index] = it->second;
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return queue.size() < depth || error; });
      if (error) throw ModelError("sample cache: preprocessing failed");
      Pending p{index++, obs, truth};
      if (p.obs.stereo) {  // the source may reuse its image buffers once the visitor returns
        p.obs.stereo->left = obs.stereo->left.clone();
        p.obs.stereo->right = obs.stereo->right.clone();
      }
      queue.push_back(std::move(p));
      cv.notify_all();
    });
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(m);
      done = true;
      if (!error) error = std::current_exception();
    }
    cv.notify_all();
    for (auto& t : threads) t.join();
    std::rethrow_exception(error);
  }
  {
    std::lock_guard<std::mutex> lock(m);
    done = true;
  }
  cv.notify_all();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (index != n) throw ModelError("sample cache: the source delivered " + std::to_string(index) + " of " +
                                   std::to_string(n) + " samples");

  // The ranges behind the heatmaps: measured, or the paper's per-case Gaussian draws.
  std::vector<Eigen::VectorXd> used = measured;
  const OafmOptions& o = pre.config().oafm;
  if (o.acoustic_sampling == AcousticSampling::kPaperGaussian) {
    std::vector<CaseRangeStatistics> stats(cache.case_ids_.size(), CaseRangeStatistics(cache.rangers_, o.lower_m, o.upper_m));
    for (std::size_t i = 0; i < n; ++i) stats[cache.case_index_[i]].add(measured[i]);
    std::vector<std::vector<RangerStatistics>> finished;
    for (const auto& s : stats) finished.push_back(s.finish(o.min_valid_fraction));
    const GaussianRangeSampler sampler(o.sampling_seed);
    std::vector<std::uint64_t> within(cache.case_ids_.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = cache.case_index_[i];
      used[i] = sampler.sample(finished[c], case_key(cache.case_ids_[c]), within[c]++);
    }
  }
  parallel_for(n, workers, [&](std::size_t i) {
    PreprocessedSample s;
    pre.preprocess_ranges(used[i], s);
    std::copy(s.heatmap.begin(), s.heatmap.end(),
              cache.heatmap_.begin() + static_cast<std::ptrdiff_t>(i * cache.layout_.heatmap_bytes));
    std::copy(s.ranges.begin(), s.ranges.end(),
              cache.range_features_.begin() + static_cast<std::ptrdiff_t>(i * cache.layout_.range_values));
    for (std::size_t j = 0; j < cache.rangers_ && j < static_cast<std::size_t>(used[i].size()); ++j)
      cache.ranges_used_[i * cache.rangers_ + j] = static_cast<float>(used[i][static_cast<Eigen::Index>(j)]);
  });
  return cache;
}

std::string SampleCache::key(const std::string& dataset_key, const SamplePreprocessor& pre) {
  const std::string text = dataset_key + "\n" + pre.preprocessing_id();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(case_key(text)));
  return hex;
}

void SampleCache::save(const std::string& path, const std::string& key) const {
  const std::string tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof kMagic);
    write_string(out, key);
    for (const std::uint64_t v : {static_cast<std::uint64_t>(layout_.size_px), std::uint64_t{layout_.rgb_bytes},
                                  std::uint64_t{layout_.heatmap_bytes}, std::uint64_t{layout_.pressure_values},
                                  std::uint64_t{layout_.range_values}, std::uint64_t{rangers_},
                                  std::uint64_t{size()}, std::uint64_t{case_ids_.size()}})
      write_pod(out, v);
    for (const auto& id : case_ids_) write_string(out, id);
    write_vec(out, rgb_);
    write_vec(out, heatmap_);
    write_vec(out, pressure_);
    write_vec(out, range_features_);
    write_vec(out, targets_);
    write_vec(out, ranges_used_);
    write_vec(out, case_index_);
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw DataError(path + ": cannot write the sample cache");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw DataError(path + ": cannot write the sample cache (" + ec.message() + ")");
  }
}

std::optional<SampleCache> SampleCache::load(const std::string& path, const std::string& key,
                                             const SampleLayout& layout) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  char magic[sizeof kMagic];
  std::string stored_key;
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0) return std::nullopt;
  if (!read_string(in, stored_key) || stored_key != key) return std::nullopt;
  std::uint64_t v[8];
  for (auto& x : v)
    if (!read_pod(in, x)) return std::nullopt;
  SampleCache c;
  c.layout_ = {static_cast<int>(v[0]), v[1], v[2], v[3], v[4]};
  if (!(c.layout_ == layout)) return std::nullopt;
  c.rangers_ = v[5];
  const std::uint64_t n = v[6];
  c.case_ids_.resize(v[7]);
  for (auto& id : c.case_ids_)
    if (!read_string(in, id)) return std::nullopt;
  const bool ok = read_vec(in, c.rgb_, n * layout.rgb_bytes) && read_vec(in, c.heatmap_, n * layout.heatmap_bytes) &&
                  read_vec(in, c.pressure_, n * layout.pressure_values) &&
                  read_vec(in, c.range_features_, n * layout.range_values) && read_vec(in, c.targets_, 3 * n) &&
                  read_vec(in, c.ranges_used_, n * c.rangers_) && read_vec(in, c.case_index_, n);
  if (!ok) return std::nullopt;
  return c;
}

SampleCache SampleCache::open_or_build(const std::string& dir, const std::string& dataset_key,
                                       const LabelledSource& source, const SamplePreprocessor& pre, int workers) {
  const std::string k = key(dataset_key, pre);
  const std::string path = (std::filesystem::path(dir) / ("samples_" + k + ".bin")).string();
  if (auto cached = load(path, k, pre.layout()); cached && cached->size() == source.size()) return std::move(*cached);
  std::error_code dir_error;
  std::filesystem::create_directories(dir, dir_error);
  if (dir_error) throw DataError(dir + ": cannot create the sample cache's directory (" + dir_error.message() + ")");
  SampleCache c = build(source, pre, workers);
  c.save(path, k);
  return c;
}

std::vector<float> SampleCache::ranges_used(std::size_t i) const {
  return {ranges_used_.begin() + static_cast<std::ptrdiff_t>(i * rangers_),
          ranges_used_.begin() + static_cast<std::ptrdiff_t>((i + 1) * rangers_)};
}

std::size_t SampleCache::image_floats() const { return learned::image_floats(layout_); }

void SampleCache::copy_to(std::size_t i, std::size_t slot, float* image, float* pressure, float* ranges,
                          float* target) const {
  if (image && layout_.rgb_bytes)
    decode_image(layout_, &rgb_[i * layout_.rgb_bytes],
                 layout_.heatmap_bytes ? &heatmap_[i * layout_.heatmap_bytes] : nullptr, image + slot * image_floats());
  if (pressure && layout_.pressure_values)
    std::copy_n(&pressure_[i * layout_.pressure_values], layout_.pressure_values, pressure + slot * layout_.pressure_values);
  if (ranges && layout_.range_values)
    std::copy_n(&range_features_[i * layout_.range_values], layout_.range_values, ranges + slot * layout_.range_values);
  if (target) std::copy_n(&targets_[3 * i], 3, target + 3 * slot);
}

}  // namespace trifuse::learned
