#include "case_yaml.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "layout.hpp"

namespace trifuse::data::detail {

namespace {

// A name in the case directory itself: no directory part, not . or ..
bool is_plain_file_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

void require_file_name(Problems& p, const std::optional<std::string>& name, const std::string& key) {
  if (name)
    p.require(is_plain_file_name(*name), key, "expected a file name in the case directory, got '" + *name + "'");
}

// config:: locates a problem as "<source>:<line>:<col>: <key path>: <message>" (or "<source>:
// <key path>: ..." when the line is unknown); a DataProblem keeps the file and line apart.
DataProblem to_data_problem(const std::string& source, const std::string& located) {
  DataProblem d{source, 0, located};
  if (located.compare(0, source.size() + 1, source + ":") != 0) return d;
  std::string rest = located.substr(source.size() + 1);
  std::size_t i = 0;
  while (i < rest.size() && std::isdigit(static_cast<unsigned char>(rest[i]))) ++i;
  if (i > 0 && i < rest.size() && rest[i] == ':') {
    d.line = std::stoi(rest.substr(0, i));
    std::size_t j = i + 1;
    while (j < rest.size() && std::isdigit(static_cast<unsigned char>(rest[j]))) ++j;
    rest = rest.substr(j < rest.size() && rest[j] == ':' ? j + 1 : i + 1);
  }
  while (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  d.message = rest;
  return d;
}

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

}  // namespace

std::vector<Problem> CaseYaml::validate() const {
  Problems p;
  p.require(std::isfinite(truth.x_m), "truth.x_m", "must be a finite number");
  p.require(std::isfinite(truth.y_m), "truth.y_m", "must be a finite number");
  p.require(std::isfinite(truth.heading_rad), "truth.heading_rad", "must be a finite number");
  p.require(!environment.IsDefined() || environment.IsNull() || environment.IsMap(), "environment",
            "expected a mapping or null");
  require_file_name(p, camera.file, "camera.index");
  require_file_name(p, acoustic.file, "acoustic.file");
  require_file_name(p, pressure.file, "pressure.file");
  if (truth_series) require_file_name(p, truth_series->file, "truth_series.file");
  return p.take();
}

YAML::Node case_yaml_node(const CaseYaml& c) {
  YAML::Node n = config::to_yaml(c);
  if (!c.truth_series) n.remove("truth_series");
  return n;
}

CaseYamlRead read_case_yaml(const std::string& path, const std::string& id) {
  CaseYamlRead out;
  out.yaml.id = id;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.problems.push_back({path, 0, "missing file"});
    return out;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    out.problems.push_back({path, e.mark.line + 1, "YAML syntax error: " + e.msg});
    return out;
  }
  if (!root.IsMap()) {
    out.problems.push_back({path, line_of(root), "expected a mapping, got " + config::detail::describe_node(root)});
    return out;
  }
  out.read = true;
  std::vector<std::string> located;
  config::read_into(out.yaml, root, path, "", located);
  const auto invalid = config::locate_problems(out.yaml.validate(), root, path);
  located.insert(located.end(), invalid.begin(), invalid.end());
  for (const auto& l : located) out.problems.push_back(to_data_problem(path, l));
  const YAML::Node& croot = root;
  const YAML::Node idn = croot["id"];
  if (idn.IsDefined() && idn.IsScalar() && out.yaml.id != id)
    out.problems.push_back({path, line_of(idn), "id: '" + out.yaml.id + "' does not match the case directory '" + id + "'"});
  out.yaml.id = id;
  out.camera_line = line_of(croot["camera"]);
  out.acoustic_line = line_of(croot["acoustic"]);
  out.pressure_line = line_of(croot["pressure"]);
  const YAML::Node ts = croot["truth_series"];
  out.truth_series_line = line_of(ts);
  out.has_truth_series = ts.IsDefined() && ts.IsMap();
  return out;
}

}  // namespace trifuse::data::detail
