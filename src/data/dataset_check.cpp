#include "trifuse/data/dataset_check.hpp"

#include <cstdlib>
#include <filesystem>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include "case_files.hpp"
#include "layout.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_header.hpp"

namespace trifuse::data {

namespace fs = std::filesystem;

std::vector<Problem> CheckOptions::validate() const {
  Problems p;
  p.require(image_sample_every >= 1, "image_sample_every", "must be >= 1 (got " + std::to_string(image_sample_every) + ")");
  p.require(max_problems >= 0, "max_problems", "must be >= 0 (got " + std::to_string(max_problems) + ")");
  return p.take();
}

namespace {

struct StopChecking {};

// Turns a ConfigError line "file:line:col: message" into a DataProblem for `file`.
DataProblem from_config_line(const std::string& file, const std::string& text) {
  DataProblem p{file, 0, text};
  if (text.compare(0, file.size() + 1, file + ":") == 0) {
    const std::string rest = text.substr(file.size() + 1);
    char* end = nullptr;
    const long line = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() && line > 0) {
      p.line = static_cast<int>(line);
      std::string tail = end;
      // Skip ":col" and the ": " separator.
      if (!tail.empty() && tail[0] == ':') {
        std::size_t i = 1;
        while (i < tail.size() && tail[i] >= '0' && tail[i] <= '9') ++i;
        tail = tail.substr(i);
      }
      if (tail.compare(0, 2, ": ") == 0) tail = tail.substr(2);
      p.message = tail;
    } else {
      p.message = rest.compare(0, 1, " ") == 0 ? rest.substr(1) : rest;
    }
  }
  return p;
}

}  // namespace

std::vector<DataProblem> check_dataset(const std::string& dir, const CheckOptions& options,
                                       const CheckProgress& progress) {
  {
    const auto problems = options.validate();
    if (!problems.empty()) {
      std::vector<std::string> lines;
      for (const auto& p : problems) lines.push_back("check options: " + p.to_string());
      throw ConfigError(lines);
    }
  }
  std::vector<DataProblem> out;
  const detail::Report report = [&](const DataProblem& p) {
    out.push_back(p);
    if (options.max_problems > 0 && out.size() >= static_cast<std::size_t>(options.max_problems)) throw StopChecking{};
  };

  try {
    const std::string yaml_path = layout::dataset_yaml(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      report({dir, 0, "missing dataset directory"});
      return out;
    }
    if (!fs::is_regular_file(yaml_path, ec)) {
      report({yaml_path, 0, "missing file"});
      return out;
    }
    std::optional<DatasetHeader> header;
    try {
      header = DatasetHeader::from_yaml(config::load_file(yaml_path), yaml_path);
    } catch (const ConfigError& e) {
      for (const auto& line : e.problems()) report(from_config_line(yaml_path, line));
      return out;  // without a rig the cases cannot be checked
    }

    const std::size_t total = header->cases.size();
    for (std::size_t ci = 0; ci < total; ++ci) {
      const std::string& id = header->cases[ci];
      const auto data = detail::load_case(dir, id, header->rig, report);
      const std::string case_dir = layout::case_dir(dir, id);
      const std::string frames_csv = layout::join(case_dir, layout::kFramesCsv);
      for (std::size_t f = 0; f < data.frames.size(); ++f) {
        const bool decode = options.decode_images && f % static_cast<std::size_t>(options.image_sample_every) == 0;
        for (const std::string* rel : {&data.frames[f].left, &data.frames[f].right}) {
          const std::string path = layout::join(case_dir, *rel);
          const std::string named = " (named at " + frames_csv + ":" + std::to_string(data.frame_lines[f]) + ")";
          if (!fs::is_regular_file(path, ec)) {
            report({path, 0, "missing file" + named});
            continue;
          }
          if (decode && cv::imread(path, cv::IMREAD_UNCHANGED).empty())
            report({path, 0, "image does not decode" + named});
        }
      }
      if (progress) progress(ci + 1, total);
    }
  } catch (const StopChecking&) {
  }
  return out;
}

}  // namespace trifuse::data
