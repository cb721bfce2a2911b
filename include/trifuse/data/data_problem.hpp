// DataProblem: one thing wrong with a dataset on disk, located by file and line.
#pragma once

#include <string>

namespace trifuse::data {

/// A problem found in a dataset: the file, the 1-based line (0 when the whole file is meant)
/// and what is wrong.
struct DataProblem {
  std::string file;
  int line = 0;
  std::string message;
  /// "file:line: message", or "file: message" when line is 0.
  std::string to_string() const {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
  }
};

}  // namespace trifuse::data
