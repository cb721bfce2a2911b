// The on-disk layout of a dataset: the only place that knows file names, CSV headers and how
// numbers are spelled in CSVs. Shared by the writer, the reader and the checker.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "trifuse/data/image_format.hpp"

namespace trifuse::data::layout {

inline constexpr const char* kDatasetYaml = "dataset.yaml";
inline constexpr const char* kCasesDir = "cases";
inline constexpr const char* kCaseYaml = "case.yaml";
inline constexpr const char* kFramesCsv = "frames.csv";
inline constexpr const char* kAcousticCsv = "acoustic.csv";
inline constexpr const char* kPressureCsv = "pressure.csv";
inline constexpr const char* kTruthCsv = "truth.csv";
inline constexpr const char* kCameraDir = "camera";
inline constexpr const char* kPartialSuffix = ".partial";

/// Column names of each CSV, in order.
std::vector<std::string> frames_columns();
std::vector<std::string> acoustic_columns();
std::vector<std::string> truth_columns();
/// t_s, still, then "<port name>_pa" per port.
std::vector<std::string> pressure_columns(const std::vector<std::string>& port_names);
/// The header line of a CSV (columns joined by commas, no newline).
std::string header_line(const std::vector<std::string>& columns);

/// Paths (as strings, joined with '/').
std::string join(const std::string& a, const std::string& b);
std::string dataset_yaml(const std::string& dir);
std::string cases_dir(const std::string& dir);
std::string case_dir(const std::string& dir, const std::string& id);
std::string partial_case_dir(const std::string& dir, const std::string& id);
/// Image path relative to the case dir: camera/000012_left.jpg.
std::string image_name(std::size_t frame, bool left, ImageFormat format);
/// True for a relative path inside the case dir (no absolute path, no "..").
bool is_safe_relative_path(const std::string& rel);

/// A number as written in a CSV: shortest round-trip form, "nan" / "inf" / "-inf".
std::string format_number(double v);
/// Parses a CSV number (accepts nan, inf, -inf); false when `s` is not exactly one number.
bool parse_number(const std::string& s, double& out);
/// Parses a non-negative/negative decimal integer, exactly.
bool parse_int(const std::string& s, long long& out);

}  // namespace trifuse::data::layout
