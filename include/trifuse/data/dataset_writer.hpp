// DatasetWriter: writes a dataset directory case by case (docs/dataset-format.md). Cases may be
// written from several threads at once, each case from one thread. A case lives in
// cases/<id>.partial/ until its sink commits, then is renamed to cases/<id>/; dataset.yaml is
// written atomically by finish(), so a reader never sees a half-written dataset.
#pragma once

#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "trifuse/core/case_sink.hpp"
#include "trifuse/data/dataset_header.hpp"

namespace trifuse::data {

class DatasetWriter {
 public:
  /// Creates `dir` (and dir/cases) when absent. Throws ConfigError when the header is invalid.
  DatasetWriter(std::string dir, DatasetHeader header);
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Starts case `header.id`, which must be one of the dataset header's cases and not already
  /// begun. Images are encoded and written at add_frame, CSV rows streamed to their files.
  /// Thread-safe. Throws DataError when the id is unknown, repeated or the files cannot be made.
  std::unique_ptr<CaseSink> begin_case(const CaseHeader& header);

  /// Writes dataset.yaml atomically, listing the cases in header order. Throws DataError
  /// naming every case of the header that was not committed.
  void finish();

  const std::string& dir() const { return dir_; }
  const DatasetHeader& header() const { return header_; }

 private:
  friend class CaseWriter;
  void on_committed(const std::string& id);
  void on_dropped(const std::string& id);

  std::string dir_;
  DatasetHeader header_;
  std::mutex mutex_;
  std::set<std::string> begun_;
  std::set<std::string> committed_;
};

}  // namespace trifuse::data
