// DatasetReader: opens a dataset directory written by DatasetWriter (docs/dataset-format.md).
#pragma once

#include <string>
#include <vector>

#include "trifuse/data/case_reader.hpp"
#include "trifuse/data/dataset_header.hpp"

namespace trifuse::data {

/// Immutable after construction: its const methods may be called from several threads at once
/// (the harness's workers share one reader), and so may those of the CaseReaders it opens.
class DatasetReader {
 public:
  /// Parses DIR/dataset.yaml. Throws DataError when it is missing, ConfigError naming file,
  /// line and key when it is malformed.
  explicit DatasetReader(std::string dir);

  const std::string& dir() const { return dir_; }
  const DatasetHeader& header() const { return header_; }
  const std::vector<std::string>& case_ids() const { return header_.cases; }
  bool has_case(const std::string& id) const;
  /// Opens one case. Throws DataError when the id is not in the dataset or the case is broken.
  CaseReader open_case(const std::string& id) const;

 private:
  std::string dir_;
  DatasetHeader header_;
};

}  // namespace trifuse::data
