// Shared pieces of the libFuzzer targets (scripts/fuzz.sh): a scratch copy of the fixture
// dataset (tests/data/fixture: one sound case, c0, cut from the quick dataset), writing the
// fuzzed bytes into one of its files, and the check that every error a reader throws names the
// file it is about.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "trifuse/core/error.hpp"

#ifndef TRIFUSE_FUZZ_FIXTURE_DIR
#define TRIFUSE_FUZZ_FIXTURE_DIR TRIFUSE_SOURCE_DIR "/tests/data/fixture"
#endif

namespace trifuse::fuzz {

namespace fs = std::filesystem;

/// A finding: under libFuzzer (TRIFUSE_FUZZING) an abort, which it records as a crash input;
/// in the regression test (tests/data/fuzz_regression_test.cpp) an exception, a test failure.
[[noreturn]] inline void finding(const std::string& message) {
#ifdef TRIFUSE_FUZZING
  std::fprintf(stderr, "%s\n", message.c_str());
  std::abort();
#else
  throw std::logic_error(message);
#endif
}

/// A private copy of tests/data/fixture under /dev/shm (or $TMPDIR), made once per process.
inline const std::string& scratch_dataset() {
  static const std::string dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("trifuse-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::copy(TRIFUSE_FUZZ_FIXTURE_DIR, d, fs::copy_options::recursive);
    return d.string();
  }();
  return dir;
}

/// Path of `relative` inside the fixture (the pristine copy, never written).
inline std::string fixture_path(const std::string& relative) {
  return (fs::path(TRIFUSE_FUZZ_FIXTURE_DIR) / relative).string();
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Restores `relative` in the scratch dataset from the fixture.
inline void restore(const std::string& relative) {
  write_bytes((fs::path(scratch_dataset()) / relative).string(), read_bytes(fixture_path(relative)));
}

/// Restores the listed files of the scratch dataset when it goes out of scope, so that a
/// finding (an exception in the regression test) leaves the next input a pristine fixture.
class RestoreOnExit {
 public:
  explicit RestoreOnExit(std::vector<std::string> relative) : relative_(std::move(relative)) {}
  RestoreOnExit(const RestoreOnExit&) = delete;
  RestoreOnExit& operator=(const RestoreOnExit&) = delete;
  ~RestoreOnExit() {
    for (const auto& r : relative_) restore(r);
  }

 private:
  std::vector<std::string> relative_;
};

/// A reader's error must name where the problem is; one that does not is a finding.
inline void require_names(const trifuse::Error& e, const std::vector<std::string>& any_of) {
  const std::string what = e.what();
  for (const auto& s : any_of)
    if (what.find(s) != std::string::npos) return;
  finding("error names none of the expected sources:\n" + what);
}

/// Splits "<file bytes>\0<line>\n<line>..." into the file and the override lines (the config
/// fuzzers' input format: a YAML file, then `--set` assignments).
inline std::string split_overrides(const std::string& input, std::vector<std::string>& overrides) {
  const std::size_t nul = input.find('\0');
  if (nul == std::string::npos) return input;
  std::size_t pos = nul + 1;
  while (pos <= input.size()) {
    std::size_t end = input.find_first_of(std::string("\n\0", 2), pos);
    if (end == std::string::npos) end = input.size();
    if (end > pos) overrides.push_back(input.substr(pos, end - pos));
    pos = end + 1;
  }
  return input.substr(0, nul);
}

}  // namespace trifuse::fuzz
