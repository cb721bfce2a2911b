#include "trifuse/data/dataset_source.hpp"

#include <fstream>
#include <numeric>
#include <sstream>


#include "trifuse/core/error.hpp"

namespace trifuse::data {

namespace {
void check_options(const ObservationOptions& options) {
  const auto problems = options.validate();
  if (problems.empty()) return;
  std::vector<std::string> lines;
  for (const auto& p : problems) lines.push_back("observation options: " + p.to_string());
  throw ConfigError(lines);
}
}  // namespace

DatasetSource::DatasetSource(DatasetReader reader, ObservationOptions options)
    : DatasetSource(reader, reader.case_ids(), {}, options) {}

DatasetSource::DatasetSource(DatasetReader reader, std::vector<std::string> case_ids,
                             std::vector<std::vector<std::size_t>> frames, ObservationOptions options)
    : reader_(std::move(reader)), case_ids_(std::move(case_ids)), options_(options) {
  check_options(options_);
  if (!frames.empty() && frames.size() != case_ids_.size())
    throw DataError(reader_.dir() + ": " + std::to_string(frames.size()) + " frame lists for " +
                    std::to_string(case_ids_.size()) + " cases");
  frames_.resize(case_ids_.size());
  for (std::size_t i = 0; i < case_ids_.size(); ++i) {
    const CaseReader c = reader_.open_case(case_ids_[i]);
    if (frames.empty() || frames[i].empty()) {
      frames_[i].resize(c.frame_count());
      std::iota(frames_[i].begin(), frames_[i].end(), std::size_t{0});
    } else {
      for (const std::size_t f : frames[i])
        if (f >= c.frame_count())
          throw DataError(c.dir() + ": frame " + std::to_string(f) + " out of range (" +
                          std::to_string(c.frame_count()) + " frames)");
      frames_[i] = frames[i];
    }
    size_ += frames_[i].size();
  }
}

void DatasetSource::for_each(const Visitor& visit) const {
  for (std::size_t i = 0; i < case_ids_.size(); ++i) {
    const CaseReader c = reader_.open_case(case_ids_[i]);
    for (const std::size_t f : frames_[i]) {
      const Observation obs = c.observation(f, options_);
      visit(obs, c.truth_at(obs.t_s));
    }
  }
}

}  // namespace trifuse::data

namespace trifuse::data {

std::string DatasetSource::content_key() const {
  std::ostringstream key;
  std::ifstream header(reader_.dir() + "/dataset.yaml", std::ios::binary);
  // The modality switches are left out: they choose which parts are delivered, not their values.
  key << header.rdbuf() << "\n--\nwindow " << options_.pressure_window_samples << " x " << options_.pressure_period_s
      << " s, max range age " << options_.max_range_age_s << " s";
  // Keys written before the ping history existed stay valid while it has its default length.
  if (options_.range_history_pings != ObservationOptions{}.range_history_pings)
    key << ", " << options_.range_history_pings << " previous pings";
  key << "\n--\n";
  for (std::size_t i = 0; i < case_ids_.size(); ++i) {
    key << case_ids_[i] << ':';
    for (const std::size_t f : frames_[i]) key << ' ' << f;
    key << '\n';
  }
  return key.str();
}

}  // namespace trifuse::data
