// Configuration I/O for options structs.
//
// An options struct lists its fields once, in a `fields` member template:
//
//   struct CameraOptions {
//     int width_px = 320;
//     template <class V> void fields(V& v) { v("width_px", width_px, "image width [px]"); }
//     std::vector<Problem> validate() const;   // optional: every problem at once
//   };
//
// and the same list serves reading (config::load: defaults for absent keys, unknown keys and
// wrong types rejected with the file, line and key path), writing (config::to_yaml), and
// printing what was loaded (config::dump). A key a file must give (a data file's schema, not
// an options struct with defaults) passes config::Required{doc} instead of the doc string; its
// absence is reported like a wrong type. Dotted overrides (`--set a.b=value`) are applied to
// the YAML tree before it is read, so they are validated like the file itself.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "trifuse/core/direction.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/core/problem.hpp"

namespace trifuse::config {

/// Specialize to make an enum readable and writable by name:
///   template <> struct EnumNames<Foo> { static std::vector<std::pair<Foo, const char*>> items(); };
template <class E>
struct EnumNames;

class Reader;

/// The doc argument of a field that a file must give: `v("id", id, config::Required{"case id"})`.
/// config::load reports an absent required key ("missing key", at the enclosing mapping's line);
/// writing and printing treat it as any other field.
struct Required {
  const char* doc = nullptr;
};

namespace detail {
template <class T, class = void>
struct is_visitable : std::false_type {};
template <class T>
struct is_visitable<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<Reader&>()))>>
    : std::true_type {};
template <class T, class = void>
struct has_validate : std::false_type {};
template <class T>
struct has_validate<T, std::void_t<decltype(std::declval<const T&>().validate())>> : std::true_type {};
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_string_map : std::false_type {};
template <class T>
struct is_string_map<std::map<std::string, T>> : std::true_type {};
template <class T>
struct is_eigen_vector : std::false_type {};
template <int N>
struct is_eigen_vector<Eigen::Matrix<double, N, 1>> : std::true_type {};

/// A fixed-size matrix with more than one column: written as a sequence of rows.
template <class T>
struct is_eigen_matrix : std::false_type {};
template <int R, int C>
struct is_eigen_matrix<Eigen::Matrix<double, R, C>> : std::bool_constant<(R > 0 && C > 1)> {};

template <class T>
struct fixed_size;
template <class T, std::size_t N>
struct fixed_size<std::array<T, N>> : std::integral_constant<std::size_t, N> {};
template <int N>
struct fixed_size<Eigen::Matrix<double, N, 1>> : std::integral_constant<std::size_t, static_cast<std::size_t>(N)> {};

std::string format_double(double v);
std::string describe_node(const YAML::Node& n);
}  // namespace detail

/// Where a YAML node came from: "file:line:column", or the file alone when unknown.
std::string location(const std::string& source, const YAML::Node& node);

/// Reads an options struct from a YAML mapping. Used through config::load; public so that
/// hand-written readers (a registry factory, a polymorphic section) can reuse it.
class Reader {
 public:
  /// `problems` is shared by nested readers, so that one load reports everything at once.
  Reader(YAML::Node node, std::string source, std::string path,
         std::shared_ptr<std::vector<std::string>> problems);

  /// Reads key `key` into `value` when present; leaves the default when absent.
  template <class T>
  void operator()(const char* key, T& value, const char* /*doc*/ = nullptr) {
    seen_.insert(key);
    if (!node_.IsMap()) return;
    const YAML::Node& cnode = node_;
    const YAML::Node child = cnode[key];
    if (!child.IsDefined() || (child.IsNull() && !detail::is_optional<T>::value)) return;
    read_value(child, join(key), value);
  }

  /// Reads key `key` into `value`; reports it missing when absent. Null is a value: it is read
  /// as such (a null where a number belongs is a wrong type; a YAML::Node field takes it), except
  /// that a required std::optional is given only by a value: it stays empty unless the key has
  /// one that parses, so the caller can tell "read" from "reported".
  template <class T>
  void operator()(const char* key, T& value, Required) {
    seen_.insert(key);
    if (!node_.IsMap()) return;
    const YAML::Node& cnode = node_;
    const YAML::Node child = cnode[key];
    if (!child.IsDefined()) {
      problem(node_, join(key), "missing key");
      return;
    }
    if (detail::is_optional<T>::value && child.IsNull()) {
      problem(child, join(key), "expected a value, got null");
      return;
    }
    read_value(child, join(key), value);
  }

  /// Marks `key` as known without reading it (a key the caller handles itself).
  void accept(const std::string& key) { seen_.insert(key); }
  /// Reports every key of the mapping that no operator() or accept() call named.
  void finish();
  /// Records a problem at `path` (a path relative to the document root), with its location.
  void problem(const YAML::Node& at, const std::string& path, const std::string& message);
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  template <class T>
  void read_value(const YAML::Node& n, const std::string& path, T& value) {
    if constexpr (detail::is_visitable<T>::value) {
      if (!n.IsMap()) {
        problem(n, path, "expected a mapping, got " + detail::describe_node(n));
        return;
      }
      Reader child(n, source_, path, problems_);
      value.fields(child);
      child.finish();
    } else if constexpr (detail::is_optional<T>::value) {
      if (n.IsNull()) {
        value.reset();
        return;
      }
      typename T::value_type inner = value ? *value : typename T::value_type{};
      const std::size_t before = problems_->size();
      read_value(n, path, inner);
      if (problems_->size() == before) value = std::move(inner);
    } else if constexpr (detail::is_vector<T>::value) {
      if (!n.IsSequence()) {
        problem(n, path, "expected a sequence, got " + detail::describe_node(n));
        return;
      }
      T out(n.size());
      for (std::size_t i = 0; i < n.size(); ++i)
        read_value(n[i], path + "[" + std::to_string(i) + "]", out[i]);
      value = std::move(out);
    } else if constexpr (detail::is_std_array<T>::value || detail::is_eigen_vector<T>::value) {
      constexpr std::size_t N = detail::fixed_size<T>::value;
      using Element = std::decay_t<decltype(value[0])>;
      if (!n.IsSequence() || n.size() != N) {
        problem(n, path, "expected a sequence of " + std::to_string(N) +
                             (std::is_arithmetic_v<Element> ? " numbers" : " items") + ", got " + detail::describe_node(n));
        return;
      }
      for (std::size_t i = 0; i < N; ++i) read_value(n[i], path + "[" + std::to_string(i) + "]", value[i]);
    } else if constexpr (detail::is_eigen_matrix<T>::value) {
      if (!n.IsSequence() || n.size() != static_cast<std::size_t>(T::RowsAtCompileTime)) {
        problem(n, path, "expected " + std::to_string(T::RowsAtCompileTime) + " rows of " +
                             std::to_string(T::ColsAtCompileTime) + " numbers, got " + detail::describe_node(n));
        return;
      }
      for (int r = 0; r < T::RowsAtCompileTime; ++r) {
        Eigen::Matrix<double, T::ColsAtCompileTime, 1> row = value.row(r).transpose();
        read_value(n[static_cast<std::size_t>(r)], path + "[" + std::to_string(r) + "]", row);
        value.row(r) = row.transpose();
      }
    } else if constexpr (detail::is_string_map<T>::value) {
      if (!n.IsMap()) {
        problem(n, path, "expected a mapping, got " + detail::describe_node(n));
        return;
      }
      T out;
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        read_value(kv.second, path + "." + k, out[k]);
      }
      value = std::move(out);
    } else if constexpr (std::is_same_v<T, YAML::Node>) {
      // Shared, not cloned: YAML::Clone drops the marks that let a later reader of this node
      // (an estimator's options, through the registry) name the file's line and column.
      value = n;
    } else {
      read_scalar(n, path, value);
    }
  }

  template <class T>
  void read_scalar(const YAML::Node& n, const std::string& path, T& value) {
    if constexpr (std::is_enum_v<T>) {
      const auto items = EnumNames<T>::items();
      std::string names;
      if (n.IsScalar()) {
        const std::string s = n.Scalar();
        for (const auto& [e, name] : items)
          if (s == name) {
            value = e;
            return;
          }
      }
      for (const auto& item : items) names += std::string(names.empty() ? "" : ", ") + item.second;
      problem(n, path, "expected one of {" + names + "}, got " + detail::describe_node(n));
    } else {
      static_assert(std::is_arithmetic_v<T> || std::is_same_v<T, std::string>,
                    "config::Reader: unsupported field type");
      if (!n.IsScalar()) {
        problem(n, path, std::string("expected ") + type_name<T>() + ", got " + detail::describe_node(n));
        return;
      }
      T parsed{};
      if (!parse_scalar(n.Scalar(), parsed)) {
        problem(n, path, std::string("expected ") + type_name<T>() + ", got " + detail::describe_node(n));
        return;
      }
      value = parsed;
    }
  }

  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean";
    else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "a non-negative integer";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else return "a string";
  }

  static bool parse_scalar(const std::string& s, bool& out);
  static bool parse_scalar(const std::string& s, int& out);
  static bool parse_scalar(const std::string& s, long& out);
  static bool parse_scalar(const std::string& s, long long& out);
  static bool parse_scalar(const std::string& s, unsigned& out);
  static bool parse_scalar(const std::string& s, unsigned long& out);
  static bool parse_scalar(const std::string& s, unsigned long long& out);
  static bool parse_scalar(const std::string& s, double& out);
  static bool parse_scalar(const std::string& s, float& out);
  static bool parse_scalar(const std::string& s, std::string& out);

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::shared_ptr<std::vector<std::string>> problems_;
  std::set<std::string> seen_;
};

/// Writes an options struct to a YAML mapping (field order as in fields()).
class Writer {
 public:
  template <class T>
  void operator()(const char* key, const T& value, const char* /*doc*/ = nullptr) {
    if constexpr (detail::is_optional<T>::value) {
      if (!value) {
        node_[key] = YAML::Node(YAML::NodeType::Null);
        return;
      }
    }
    node_[key] = encode(value);
  }
  template <class T>
  void operator()(const char* key, const T& value, Required) {
    (*this)(key, value);
  }
  const YAML::Node& node() const { return node_; }

  template <class T>
  static YAML::Node encode(const T& value) {
    if constexpr (detail::is_visitable<T>::value) {
      Writer w;
      const_cast<T&>(value).fields(w);  // fields() only reads through a Writer
      return w.node_;
    } else if constexpr (detail::is_optional<T>::value) {
      return value ? encode(*value) : YAML::Node(YAML::NodeType::Null);
    } else if constexpr (detail::is_vector<T>::value || detail::is_std_array<T>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (const auto& e : value) seq.push_back(encode(e));
      if (std::is_arithmetic_v<std::decay_t<decltype(*std::begin(value))>>) seq.SetStyle(YAML::EmitterStyle::Flow);
      return seq;
    } else if constexpr (detail::is_eigen_vector<T>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int i = 0; i < value.size(); ++i) seq.push_back(encode(value[i]));
      seq.SetStyle(YAML::EmitterStyle::Flow);
      return seq;
    } else if constexpr (detail::is_eigen_matrix<T>::value) {
      YAML::Node rows(YAML::NodeType::Sequence);
      for (int r = 0; r < T::RowsAtCompileTime; ++r)
        rows.push_back(encode(Eigen::Matrix<double, T::ColsAtCompileTime, 1>(value.row(r).transpose())));
      return rows;
    } else if constexpr (detail::is_string_map<T>::value) {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& [k, v] : value) map[k] = encode(v);
      return map;
    } else if constexpr (std::is_same_v<T, YAML::Node>) {
      return YAML::Clone(value);
    } else if constexpr (std::is_enum_v<T>) {
      for (const auto& [e, name] : EnumNames<T>::items())
        if (e == value) return YAML::Node(std::string(name));
      return YAML::Node(static_cast<int>(value));
    } else if constexpr (std::is_floating_point_v<T>) {
      return YAML::Node(detail::format_double(static_cast<double>(value)));
    } else if constexpr (std::is_same_v<T, bool>) {
      return YAML::Node(value ? "true" : "false");
    } else {
      return YAML::Node(value);
    }
  }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

/// Parses a YAML file; a syntax error becomes a ConfigError naming the file and line.
YAML::Node load_file(const std::string& path);
/// Parses YAML text; `source` names it in errors.
YAML::Node load_string(const std::string& text, const std::string& source);

/// Applies one override "dotted.key=value" to `root`; the value is parsed as YAML, so
/// `--set rangers[1].yaw_deg=5` or `--set camera.size=[640,480]` work. Sequence elements are
/// addressed as key[i] or key.i. Throws ConfigError when the assignment is malformed or walks
/// through a scalar.
void apply_override(YAML::Node& root, const std::string& assignment);
void apply_overrides(YAML::Node& root, const std::vector<std::string>& assignments);

/// Finds the node at a dotted path ("a.b[2].c"), or an undefined node.
YAML::Node find(const YAML::Node& root, const std::string& path);

/// Reads a T from `node` (a mapping; absent keys keep T's defaults), rejecting unknown keys and
/// wrong types, and runs T::validate() when T has one. Throws ConfigError listing every problem
/// of both kinds at once, each "file:line:col: key.path: message".
template <class T>
T load(const YAML::Node& node, const std::string& source, const std::string& path = "");

/// Same, into an existing value (its current fields are the defaults).
template <class T>
void load_into(T& value, const YAML::Node& node, const std::string& source, const std::string& path = "");

/// Loads a file's node into `value`, then applies `overrides` ("dotted.key=value") on top of the
/// resolved values, so an override can name any key, an element of a default list included
/// (`--set rig.rangers[0].yaw_deg=-12` with a file that never lists the rangers), and validates
/// once. Every problem is reported at once, located in the file or named by its `--set`.
template <class T>
void load_with_overrides(T& value, const YAML::Node& file_node, const std::string& source,
                         const std::vector<std::string>& overrides);

/// Parses `node` into `value` without validating, appending every parse problem (unknown key,
/// wrong type) to `problems`. The building block of the loaders above.
template <class T>
void read_into(T& value, const YAML::Node& node, const std::string& source, const std::string& path,
               std::vector<std::string>& problems);

/// The YAML form of an options struct.
template <class T>
YAML::Node to_yaml(const T& value) {
  return Writer::encode(value);
}
/// YAML text of a node (block style), for printing what was loaded and for writing files.
std::string dump(const YAML::Node& node);

/// Formats validation problems, each located in `root` (file:line:col of its key) or, when its
/// key was set by one of `overrides`, named by that override.
std::vector<std::string> locate_problems(const std::vector<Problem>& problems, const YAML::Node& root,
                                         const std::string& source, const std::string& path = "",
                                         const std::vector<std::string>& overrides = {});
/// Throws ConfigError for `problems` (a no-op when empty), located as locate_problems does.
void throw_if_problems(const std::vector<Problem>& problems, const YAML::Node& root,
                       const std::string& source, const std::string& path = "");

template <class T>
void read_into(T& value, const YAML::Node& node, const std::string& source, const std::string& path,
               std::vector<std::string>& problems) {
  auto shared = std::make_shared<std::vector<std::string>>();
  YAML::Node root = node.IsDefined() && !node.IsNull() ? node : YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    problems.push_back(location(source, root) + ": " + (path.empty() ? std::string("document") : path) +
                       ": expected a mapping, got " + detail::describe_node(root));
    return;
  }
  Reader reader(root, source, path, shared);
  value.fields(reader);
  reader.finish();
  problems.insert(problems.end(), shared->begin(), shared->end());
}

template <class T>
void load_into(T& value, const YAML::Node& node, const std::string& source, const std::string& path) {
  std::vector<std::string> problems;
  read_into(value, node, source, path, problems);
  if constexpr (detail::has_validate<T>::value) {
    const auto invalid = locate_problems(value.validate(), node, source, path);
    problems.insert(problems.end(), invalid.begin(), invalid.end());
  }
  if (!problems.empty()) throw ConfigError(problems);
}

template <class T>
void load_with_overrides(T& value, const YAML::Node& file_node, const std::string& source,
                         const std::vector<std::string>& overrides) {
  std::vector<std::string> problems;
  read_into(value, file_node, source, "", problems);
  if (!overrides.empty()) {
    YAML::Node resolved = to_yaml(value);
    apply_overrides(resolved, overrides);  // malformed assignments throw here
    read_into(value, resolved, "--set", "", problems);
  }
  if constexpr (detail::has_validate<T>::value) {
    const auto invalid = locate_problems(value.validate(), file_node, source, "", overrides);
    problems.insert(problems.end(), invalid.begin(), invalid.end());
  }
  if (!problems.empty()) throw ConfigError(problems);
}

template <class T>
T load(const YAML::Node& node, const std::string& source, const std::string& path) {
  T value{};
  load_into(value, node, source, path);
  return value;
}

/// Directions read and write as the paper's codes L, S, R.
template <>
struct EnumNames<Direction> {
  static std::vector<std::pair<Direction, const char*>> items() {
    return {{Direction::kLeft, "L"}, {Direction::kStraight, "S"}, {Direction::kRight, "R"}};
  }
};

}  // namespace trifuse::config
