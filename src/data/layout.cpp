#include "layout.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "trifuse/core/config.hpp"

namespace trifuse::data::layout {

std::vector<std::string> frames_columns() { return {"index", "t_s", "left", "right"}; }
std::vector<std::string> acoustic_columns() { return {"t_s", "sensor", "range_m"}; }
std::vector<std::string> truth_columns() { return {"t_s", "x_m", "y_m", "heading_rad", "direction"}; }
std::vector<std::string> pressure_columns(const std::vector<std::string>& port_names) {
  std::vector<std::string> cols{"t_s", "still"};
  for (const auto& n : port_names) cols.push_back(n + "_pa");
  return cols;
}

std::string header_line(const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  return out;
}

std::string join(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  return a.back() == '/' ? a + b : a + "/" + b;
}
std::string dataset_yaml(const std::string& dir) { return join(dir, kDatasetYaml); }
std::string cases_dir(const std::string& dir) { return join(dir, kCasesDir); }
std::string case_dir(const std::string& dir, const std::string& id) { return join(cases_dir(dir), id); }
std::string partial_case_dir(const std::string& dir, const std::string& id) {
  return case_dir(dir, id) + kPartialSuffix;
}

std::string image_name(std::size_t frame, bool left, ImageFormat format) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu", frame);
  return std::string(kCameraDir) + "/" + buf + (left ? "_left" : "_right") + image_extension(format);
}

bool is_safe_relative_path(const std::string& rel) {
  if (rel.empty() || rel.front() == '/') return false;
  std::size_t start = 0;
  while (start <= rel.size()) {
    const std::size_t end = rel.find('/', start);
    const std::string part = rel.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (part.empty() || part == "." || part == "..") return false;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return true;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return config::detail::format_double(v);
}

bool parse_number(const std::string& s, double& out) {
  if (s == "nan" || s == "NaN" || s == ".nan") return (out = std::numeric_limits<double>::quiet_NaN()), true;
  if (s == "inf" || s == "+inf") return (out = std::numeric_limits<double>::infinity()), true;
  if (s == "-inf") return (out = -std::numeric_limits<double>::infinity()), true;
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  const auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last;
}

bool parse_int(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

}  // namespace trifuse::data::layout
