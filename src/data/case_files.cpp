#include "case_files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "case_yaml.hpp"
#include "layout.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/direction.hpp"

namespace trifuse::data::detail {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v) { return layout::format_number(v); }

// --- CSV ------------------------------------------------------------------------------------

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Reads a CSV whose header must be `columns`. Calls row(line, fields) for every complete data
// line with the right field count; reports structural problems. Returns the number of data
// lines (complete or not), or -1 when the file is missing or its header is wrong.
long long read_csv(const std::string& path, const std::vector<std::string>& columns, const std::string& header_note,
                   const Report& report, const std::function<void(int, const std::vector<std::string>&)>& row) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    report({path, 0, "missing file"});
    return -1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) {
    report({path, 0, "empty file (no header line)"});
    return -1;
  }
  long long data_lines = 0;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    pos = complete ? nl + 1 : text.size();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      const std::string expected = layout::header_line(columns);
      if (line != expected || !complete) {
        const auto got = split(line);
        std::string msg = !complete && line == expected
                              ? "truncated: the header line has no newline"
                              : "header '" + line + "' (" + std::to_string(got.size()) + " columns) does not match '" +
                                    expected + "' (" + std::to_string(columns.size()) + " columns)";
        if (!header_note.empty() && got.size() != columns.size()) msg += "; " + header_note;
        report({path, 1, msg});
        return -1;
      }
      continue;
    }
    if (line.empty()) {
      if (complete) report({path, line_no, "empty line"});
      continue;
    }
    ++data_lines;
    if (!complete) {
      report({path, line_no, "truncated: the last line has no newline"});
      continue;
    }
    const auto fields = split(line);
    if (fields.size() != columns.size()) {
      report({path, line_no, "truncated or malformed: expected " + std::to_string(columns.size()) + " fields, got " +
                                 std::to_string(fields.size())});
      continue;
    }
    row(line_no, fields);
  }
  return data_lines;
}

// Parses field `i` (column `name`) as a number; reports it when unparsable.
bool number_field(const std::string& path, int line, const std::vector<std::string>& f, std::size_t i,
                  const std::vector<std::string>& cols, const Report& report, double& out) {
  if (!layout::parse_number(f[i], out)) {
    report({path, line, "column '" + cols[i] + "': cannot parse '" + f[i] + "' as a number"});
    return false;
  }
  return true;
}

// Checks that timestamps never decrease and are never NaN.
class TimeCheck {
 public:
  TimeCheck(std::string path, const Report& report) : path_(std::move(path)), report_(report) {}
  bool ok(int line, double t) {
    if (!std::isfinite(t)) {
      report_({path_, line, "t_s is " + fmt(t) + " (timestamps must be finite)"});
      return false;
    }
    if (have_ && t < last_) {
      report_({path_, line, "t_s decreases: " + fmt(t) + " after " + fmt(last_) + " at line " + std::to_string(last_line_)});
      return false;
    }
    have_ = true;
    last_ = t;
    last_line_ = line;
    return true;
  }

 private:
  std::string path_;
  const Report& report_;
  bool have_ = false;
  double last_ = 0;
  int last_line_ = 0;
};

void check_count(const std::string& csv, long long got, long long declared, const std::string& what,
                 const std::string& case_yaml, int yaml_line, const Report& report) {
  if (got < 0 || declared < 0 || got == declared) return;
  report({csv, 0, "has " + std::to_string(got) + " " + what + ", " + case_yaml +
                      (yaml_line > 0 ? ":" + std::to_string(yaml_line) : "") + " declares " +
                      std::to_string(declared) + (got < declared ? " (truncated?)" : "")});
}

// The files case.yaml names, or the standard names when it is missing or lacks them (so the
// CSVs are still checked), and the declared counts, or -1 when unknown.
struct Declared {
  std::string frames_file, acoustic_file, pressure_file, truth_file;
  long long frames = -1, acoustic_rows = -1, pressure_rows = -1, still_rows = -1, truth_rows = -1;
  bool has_truth_series = false;
  int frames_line = 0, acoustic_line = 0, pressure_line = 0, truth_line = 0;
};

Declared declared(const CaseYamlRead& cy) {
  const auto name_or = [](const std::optional<std::string>& f, const char* standard) {
    return f && !f->empty() ? *f : std::string(standard);
  };
  const auto count_or = [](const std::optional<std::uint64_t>& n) { return n ? static_cast<long long>(*n) : -1LL; };
  const CaseYaml& y = cy.yaml;
  Declared d;
  d.frames_file = name_or(y.camera.file, layout::kFramesCsv);
  d.acoustic_file = name_or(y.acoustic.file, layout::kAcousticCsv);
  d.pressure_file = name_or(y.pressure.file, layout::kPressureCsv);
  d.truth_file = name_or(y.truth_series ? y.truth_series->file : std::nullopt, layout::kTruthCsv);
  d.frames = count_or(y.camera.rows);
  d.acoustic_rows = count_or(y.acoustic.rows);
  d.pressure_rows = count_or(y.pressure.rows);
  d.still_rows = count_or(y.still_rows);
  d.truth_rows = y.truth_series ? count_or(y.truth_series->rows) : -1;
  d.has_truth_series = cy.read && cy.has_truth_series;
  d.frames_line = cy.camera_line;
  d.acoustic_line = cy.acoustic_line;
  d.pressure_line = cy.pressure_line;
  d.truth_line = cy.truth_series_line;
  return d;
}

}  // namespace

CaseData load_case(const std::string& dataset_dir, const std::string& id, const SensorRig& rig,
                   const Report& report) {
  CaseData data;
  const std::string dir = layout::case_dir(dataset_dir, id);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    report({dir, 0, "missing case directory"});
    return data;
  }
  const std::string yaml_path = layout::join(dir, layout::kCaseYaml);
  const CaseYamlRead cy = read_case_yaml(yaml_path, id);
  for (const auto& p : cy.problems) report(p);
  if (cy.read) {
    data.header_ok = true;
    data.header.id = id;
    data.header.truth = cy.yaml.truth;
    data.header.environment = YAML::Clone(cy.yaml.environment);
  }
  const Declared c = declared(cy);

  // frames.csv
  {
    const std::string path = layout::join(dir, c.frames_file);
    const auto cols = layout::frames_columns();
    TimeCheck times(path, report);
    long long expected_index = 0;
    const long long n = read_csv(path, cols, "", report, [&](int line, const std::vector<std::string>& f) {
      long long index = -1;
      const long long want = expected_index++;
      if (!layout::parse_int(f[0], index)) {
        report({path, line, "column 'index': cannot parse '" + f[0] + "' as an integer"});
        return;
      }
      if (index != want) {
        report({path, line, "column 'index': " + std::to_string(index) + ", expected " + std::to_string(want) +
                                " (frames are numbered from 0 in order)"});
        return;
      }
      double t = 0;
      if (!number_field(path, line, f, 1, cols, report, t) || !times.ok(line, t)) return;
      for (int k : {2, 3}) {
        if (!layout::is_safe_relative_path(f[k])) {
          report({path, line, "column '" + cols[k] + "': '" + f[k] + "' is not a path inside the case directory"});
          return;
        }
      }
      data.frames.push_back({t, f[2], f[3]});
      data.frame_lines.push_back(line);
    });
    check_count(path, n, c.frames, "frames", yaml_path, c.frames_line, report);
  }
  // acoustic.csv
  {
    const std::string path = layout::join(dir, c.acoustic_file);
    const auto cols = layout::acoustic_columns();
    TimeCheck times(path, report);
    const int rangers = static_cast<int>(rig.rangers.size());
    const long long n = read_csv(path, cols, "", report, [&](int line, const std::vector<std::string>& f) {
      double t = 0, r = 0;
      long long sensor = 0;
      if (!number_field(path, line, f, 0, cols, report, t)) return;
      if (!layout::parse_int(f[1], sensor)) {
        report({path, line, "column 'sensor': cannot parse '" + f[1] + "' as an integer"});
        return;
      }
      if (!number_field(path, line, f, 2, cols, report, r)) return;
      if (!times.ok(line, t)) return;
      if (sensor < 0 || sensor >= rangers) {
        report({path, line, "sensor " + std::to_string(sensor) + " is out of range: the rig has " +
                                std::to_string(rangers) + " rangers (0.." + std::to_string(rangers - 1) + ")"});
        return;
      }
      if (!std::isnan(r) && !(r >= 0 && std::isfinite(r))) {
        report({path, line, "column 'range_m': " + fmt(r) + " is not a range (>= 0, or nan for no echo)"});
        return;
      }
      data.acoustic.push_back({t, static_cast<int>(sensor), r});
    });
    check_count(path, n, c.acoustic_rows, "rows", yaml_path, c.acoustic_line, report);
  }
  // pressure.csv
  {
    const std::string path = layout::join(dir, c.pressure_file);
    std::vector<std::string> names;
    for (const auto& p : rig.pressure_ports) names.push_back(p.name);
    const auto cols = layout::pressure_columns(names);
    TimeCheck times(path, report);
    long long still_rows = 0;
    const std::string note = "the rig has " + std::to_string(names.size()) + " pressure ports";
    const long long n = read_csv(path, cols, note, report, [&](int line, const std::vector<std::string>& f) {
      double t = 0;
      if (!number_field(path, line, f, 0, cols, report, t)) return;
      if (f[1] != "0" && f[1] != "1") {
        report({path, line, "column 'still': expected 0 or 1, got '" + f[1] + "'"});
        return;
      }
      const bool still = f[1] == "1";
      if (still) ++still_rows;
      PressureRow row;
      row.t_s = t;
      row.still = still;
      row.p_abs_pa.resize(static_cast<Eigen::Index>(names.size()));
      for (std::size_t i = 0; i < names.size(); ++i) {
        double p = 0;
        if (!number_field(path, line, f, i + 2, cols, report, p)) return;
        if (!std::isfinite(p)) {
          report({path, line, "column '" + cols[i + 2] + "': " + fmt(p) + " is not a pressure"});
          return;
        }
        row.p_abs_pa[static_cast<Eigen::Index>(i)] = p;
      }
      if (!times.ok(line, t)) return;
      data.pressure.push_back(std::move(row));
    });
    check_count(path, n, c.pressure_rows, "rows", yaml_path, c.pressure_line, report);
    if (n >= 0) check_count(path, still_rows, c.still_rows, "still-water rows", yaml_path, c.pressure_line, report);
  }
  // truth.csv (optional)
  {
    const std::string path = layout::join(dir, c.truth_file);
    if (c.has_truth_series) {
      const auto cols = layout::truth_columns();
      TimeCheck times(path, report);
      const long long n = read_csv(path, cols, "", report, [&](int line, const std::vector<std::string>& f) {
        TruthRow row;
        double t = 0;
        if (!number_field(path, line, f, 0, cols, report, t)) return;
        if (!number_field(path, line, f, 1, cols, report, row.truth.x_m)) return;
        if (!number_field(path, line, f, 2, cols, report, row.truth.y_m)) return;
        if (!number_field(path, line, f, 3, cols, report, row.truth.heading_rad)) return;
        const auto d = parse_direction(f[4]);
        if (!d) {
          report({path, line, "column 'direction': expected L, S or R, got '" + f[4] + "'"});
          return;
        }
        if (!std::isfinite(row.truth.x_m) || !std::isfinite(row.truth.y_m) || !std::isfinite(row.truth.heading_rad)) {
          report({path, line, "the truth must be finite"});
          return;
        }
        if (!times.ok(line, t)) return;
        row.t_s = t;
        row.truth.direction = *d;
        data.truth.push_back(row);
      });
      check_count(path, n, c.truth_rows, "rows", yaml_path, c.truth_line, report);
    } else if (cy.read && fs::exists(path, ec)) {
      report({path, 0, "present, but " + yaml_path + " has no truth_series section"});
    }
  }
  return data;
}

}  // namespace trifuse::data::detail
