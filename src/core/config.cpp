#include "trifuse/core/config.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace trifuse {

namespace {
std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}
}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : Error(join_lines(problems)), problems_(std::move(problems)) {}

std::string format_number(double v) { return config::detail::format_double(v); }

namespace config {
namespace detail {

std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);  // shortest form that round-trips
  std::string s(buf, res.ptr);
  // Keep it recognisably a float for YAML readers that care.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string describe_node(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

}  // namespace detail

std::string location(const std::string& source, const YAML::Node& node) {
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (!m.is_null() && m.line >= 0) return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
  return source;
}

Reader::Reader(YAML::Node node, std::string source, std::string path,
               std::shared_ptr<std::vector<std::string>> problems)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)), problems_(std::move(problems)) {}

void Reader::problem(const YAML::Node& at, const std::string& path, const std::string& message) {
  problems_->push_back(location(source_, at) + ": " + (path.empty() ? std::string("(root)") : path) + ": " + message);
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

void Reader::finish() {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {  // a complex key ("? [a, b]"): as<std::string> would throw
      problem(kv.first, path_.empty() ? "document" : path_,
              "a key must be a plain name, got " + detail::describe_node(kv.first));
      continue;
    }
    const std::string key = kv.first.Scalar();
    if (seen_.count(key) != 0) continue;
    // Suggest the nearest known key; list them all only when there are few.
    std::string best;
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const auto& k : seen_) {
      const std::size_t d = edit_distance(key, k);
      if (d < best_d) best_d = d, best = k;
    }
    std::string hint;
    if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3)) {
      hint = " (did you mean '" + best + "'?)";
    } else if (seen_.size() <= 12) {
      std::string known;
      for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
      hint = " (known keys here: " + known + ")";
    } else {
      hint = " (--print-config lists the known keys)";
    }
    problem(kv.first, join(key), "unknown key" + hint);
  }
}

namespace {
template <class T>
bool parse_integer(const std::string& s, T& out) {
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last;
}
}  // namespace

bool Reader::parse_scalar(const std::string& s, bool& out) {
  static const char* kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "on", "On"};
  static const char* kFalse[] = {"false", "False", "FALSE", "no", "No", "off", "Off"};
  for (const char* t : kTrue)
    if (s == t) return (out = true), true;
  for (const char* f : kFalse)
    if (s == f) return (out = false), true;
  return false;
}
bool Reader::parse_scalar(const std::string& s, int& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, long& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, long long& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, unsigned& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, unsigned long& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, unsigned long long& out) { return parse_integer(s, out); }
bool Reader::parse_scalar(const std::string& s, double& out) {
  if (s == ".nan" || s == ".NaN" || s == "nan" || s == "NaN") return (out = std::numeric_limits<double>::quiet_NaN()), true;
  if (s == ".inf" || s == "+.inf" || s == "inf") return (out = std::numeric_limits<double>::infinity()), true;
  if (s == "-.inf" || s == "-inf") return (out = -std::numeric_limits<double>::infinity()), true;
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last;
}
bool Reader::parse_scalar(const std::string& s, float& out) {
  double d = 0;
  if (!parse_scalar(s, d)) return false;
  out = static_cast<float>(d);
  return true;
}
bool Reader::parse_scalar(const std::string& s, std::string& out) {
  out = s;
  return true;
}

YAML::Node load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError({path + ": cannot open file"});
  std::stringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), path);
}

YAML::Node load_string(const std::string& text, const std::string& source) {
  try {
    YAML::Node n = YAML::Load(text);
    if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
    return n;
  } catch (const YAML::Exception& e) {
    throw ConfigError({source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                       ": YAML syntax error: " + e.msg});
  }
}

namespace {

// Splits "a.b[2].c" or "a.b.2.c" into {"a", "b", "2", "c"}; empty on malformed input.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (cur.empty() && (parts.empty() || path[i - 1] != ']')) return {};
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
      const auto close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return {};
      parts.push_back(path.substr(i + 1, close - i - 1));
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// The value of an index path part (is_index), or nullopt when it does not fit a size_t (an
// index that large is out of range of every sequence).
std::optional<std::size_t> index_value(const std::string& s) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({"--set " + assignment + ": expected dotted.key=value"});
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const auto parts = split_path(key);
  if (parts.empty()) throw ConfigError({"--set " + assignment + ": malformed key path '" + key + "'"});
  YAML::Node value = load_string(text, "--set " + key);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);

  YAML::Node cur;
  cur.reset(root);
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      if (!is_index(p))
        throw ConfigError({"--set " + assignment + ": '" + walked + "' is a sequence; '" + p + "' is not an index"});
      const auto idx_value = index_value(p);
      const std::size_t idx = idx_value.value_or(cur.size());
      if (idx >= cur.size())
        throw ConfigError({"--set " + assignment + ": index " + p + " out of range for '" + walked + "' (size " +
                           std::to_string(cur.size()) + ")"});
      if (last) {
        cur[idx] = value;
        return;
      }
      YAML::Node next = cur[idx];
      cur.reset(next);
    } else {
      if (cur.IsScalar())
        throw ConfigError({"--set " + assignment + ": '" + walked + "' is a scalar, it has no key '" + p + "'"});
      if (!cur.IsMap()) cur = YAML::Node(YAML::NodeType::Map);
      if (last) {
        cur[p] = value;
        return;
      }
      if (!cur[p].IsDefined() || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[p];
      cur.reset(next);
    }
    walked += (walked.empty() ? "" : ".") + p;
  }
}

void apply_overrides(YAML::Node& root, const std::vector<std::string>& assignments) {
  std::vector<std::string> problems;
  for (const auto& a : assignments) {
    try {
      apply_override(root, a);
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
}

YAML::Node find(const YAML::Node& root, const std::string& path) {
  YAML::Node cur = YAML::Clone(YAML::Node());  // undefined-safe start
  cur.reset(root);
  if (path.empty()) return cur;
  for (const auto& p : split_path(path)) {
    if (!cur.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (cur.IsSequence() && is_index(p)) {
      const std::size_t idx = index_value(p).value_or(cur.size());
      if (idx >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
      YAML::Node next = cur[idx];
      cur.reset(next);
    } else if (cur.IsMap()) {
      const YAML::Node& ccur = cur;
      YAML::Node next = ccur[p];
      if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
      cur.reset(next);
    } else {
      return YAML::Node(YAML::NodeType::Undefined);
    }
  }
  return cur;
}

std::string dump(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

namespace {

// The key path an override assigns, normalised to the Problem key spelling ("a.b[2].c").
std::string override_key(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto parts = split_path(assignment.substr(0, eq));
  std::string key;
  for (const auto& p : parts) key += is_index(p) ? "[" + p + "]" : (key.empty() ? "" : ".") + p;
  return key;
}

bool same_or_nested(const std::string& key, const std::string& prefix) {
  return key == prefix || (key.size() > prefix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
                           (key[prefix.size()] == '.' || key[prefix.size()] == '['));
}

}  // namespace

std::vector<std::string> locate_problems(const std::vector<Problem>& problems, const YAML::Node& root,
                                         const std::string& source, const std::string& path,
                                         const std::vector<std::string>& overrides) {
  std::vector<std::string> lines;
  for (const auto& p : problems) {
    const std::string full = path.empty() ? p.key : (p.key.empty() ? path : path + "." + p.key);
    std::string where;
    for (const auto& o : overrides) {
      const std::string k = override_key(o);
      if (!k.empty() && (same_or_nested(full, k) || same_or_nested(k, full))) where = "--set " + o;
    }
    if (where.empty()) {
      const YAML::Node at = find(root, p.key);
      where = location(source, at.IsDefined() ? at : root);
    }
    lines.push_back(where + ": " + (full.empty() ? "(root)" : full) + ": " + p.message);
  }
  return lines;
}

void throw_if_problems(const std::vector<Problem>& problems, const YAML::Node& root, const std::string& source,
                       const std::string& path) {
  if (problems.empty()) return;
  throw ConfigError(locate_problems(problems, root, source, path));
}

}  // namespace config
}  // namespace trifuse
