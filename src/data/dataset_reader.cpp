#include "trifuse/data/dataset_reader.hpp"

#include <algorithm>
#include <filesystem>

#include "layout.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::data {

DatasetReader::DatasetReader(std::string dir) : dir_(std::move(dir)) {
  const std::string path = layout::dataset_yaml(dir_);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw DataError(path + ": missing file (not a trifuse dataset?)");
  header_ = DatasetHeader::from_yaml(config::load_file(path), path);
}

bool DatasetReader::has_case(const std::string& id) const {
  return std::find(header_.cases.begin(), header_.cases.end(), id) != header_.cases.end();
}

CaseReader DatasetReader::open_case(const std::string& id) const {
  if (!has_case(id)) throw DataError(layout::dataset_yaml(dir_) + ": no case '" + id + "' in this dataset");
  return CaseReader(dir_, id, header_.rig);
}

}  // namespace trifuse::data
