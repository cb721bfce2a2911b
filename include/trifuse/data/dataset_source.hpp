// DatasetSource: a LabelledSource over dataset cases, streaming one observation at a time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "trifuse/core/labelled_source.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/data/observation_options.hpp"

namespace trifuse::data {

/// Visits the chosen frames of the chosen cases in order (cases as listed, frames ascending as
/// listed), pairing each Observation with the truth at its time. Opens one case at a time, so
/// only one frame's images are ever in memory.
class DatasetSource : public LabelledSource {
 public:
  /// Every frame of every case of the dataset.
  DatasetSource(DatasetReader reader, ObservationOptions options = {});
  /// `frames[i]` lists the frame indices of `case_ids[i]`; an empty `frames` (or an empty list
  /// for a case) means every frame. Throws DataError for an unknown case or a frame out of range,
  /// ConfigError for invalid options.
  DatasetSource(DatasetReader reader, std::vector<std::string> case_ids,
                std::vector<std::vector<std::size_t>> frames = {}, ObservationOptions options = {});

  std::size_t size() const override { return size_; }
  void for_each(const Visitor& visit) const override;
  /// The dataset's header (dataset.yaml as written), the cases and frames chosen, and how the
  /// pressure window and ranges are assembled (not which modalities are switched on).
  std::string content_key() const override;

  const std::vector<std::string>& case_ids() const { return case_ids_; }
  const ObservationOptions& options() const { return options_; }

 private:
  DatasetReader reader_;
  std::vector<std::string> case_ids_;
  std::vector<std::vector<std::size_t>> frames_;  ///< resolved: one explicit list per case
  ObservationOptions options_;
  std::size_t size_ = 0;
};

}  // namespace trifuse::data
