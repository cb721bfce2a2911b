#include "trifuse/data/dataset_header.hpp"

#include <set>

#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"

namespace trifuse::data {

std::string DatasetHeader::default_created_by() {
  return build_info::version_line();
}

DatasetHeader DatasetHeader::from_yaml(const YAML::Node& node, const std::string& source) {
  // The writer writes every key, so a missing one means a truncated or broken file; the loader
  // alone would take its default (a paper rig, no cases) without a word.
  std::vector<std::string> problems;
  if (node.IsMap()) {
    const YAML::Node& cnode = node;
    for (const char* key : {"format", "rig", "images", "cases"})
      if (!cnode[key].IsDefined())
        problems.push_back(source + ": " + key + ": missing (every dataset.yaml has it: is the file truncated?)");
  }
  try {
    DatasetHeader h = config::load<DatasetHeader>(node, source);
    if (problems.empty()) return h;
  } catch (const ConfigError& e) {
    problems.insert(problems.end(), e.problems().begin(), e.problems().end());
  }
  throw ConfigError(problems);
}

YAML::Node DatasetHeader::to_yaml() const { return config::to_yaml(*this); }

bool is_valid_case_id(const std::string& id) {
  if (id.empty() || id.front() == '.') return false;
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  const std::string suffix = ".partial";
  return !(id.size() >= suffix.size() && id.compare(id.size() - suffix.size(), suffix.size(), suffix) == 0);
}

std::vector<Problem> DatasetHeader::validate() const {
  Problems p;
  p.require(format == kFormat, "format", "must be " + std::string(kFormat) + " (got '" + format + "')");
  p.require(jpeg_quality >= 0 && jpeg_quality <= 100, "images.jpeg_quality",
            "must be in 0..100 (got " + std::to_string(jpeg_quality) + ")");
  p.require(generator.IsNull() || generator.IsMap(), "generator", "must be a mapping or null");
  p.nested("rig", rig.validate());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string key = "cases[" + std::to_string(i) + "]";
    p.require(is_valid_case_id(cases[i]), key,
              "'" + cases[i] + "' is not a valid case id (letters, digits, _ - . only; not .partial)");
    p.require(seen.insert(cases[i]).second, key, "duplicate case id '" + cases[i] + "'");
  }
  return p.take();
}

}  // namespace trifuse::data
