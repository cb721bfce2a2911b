// CaseYaml: the schema of a case's case.yaml (docs/dataset-format.md), one fields() list that
// the dataset writer writes and load_case reads through config:: (unknown keys, wrong types and
// missing keys reported with file, line and key path, like every config file). Internal to the
// data layer.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/config.hpp"
#include "trifuse/core/ground_truth.hpp"
#include "trifuse/core/problem.hpp"
#include "trifuse/data/data_problem.hpp"

namespace trifuse::data::detail {

/// A file of the case directory that case.yaml names, with its declared count. Both are
/// required; each is empty when it was absent or could not be read (the problem is reported).
struct CaseStream {
  std::optional<std::string> file;
  std::optional<std::uint64_t> rows;

  template <class V>
  void fields(V& v) {
    v("file", file, config::Required{"file name in the case directory"});
    v("rows", rows, config::Required{"number of data rows"});
  }
};

struct CaseYaml {
  std::string id;
  GroundTruth truth;
  YAML::Node environment = YAML::Node(YAML::NodeType::Null);  ///< free-form mapping, or null
  CaseStream camera;        ///< `camera: {index: frames.csv, frames: N}`
  CaseStream acoustic;      ///< `acoustic: {file, rows}`
  CaseStream pressure;      ///< `pressure: {file, rows, still_rows}`
  std::optional<std::uint64_t> still_rows;  ///< pressure.still_rows
  std::optional<CaseStream> truth_series;   ///< present for a moving leader only

  /// Truth finite, environment a mapping or null, every named file inside the case directory.
  std::vector<Problem> validate() const;

  template <class V>
  void fields(V& v) {
    using config::Required;
    v("id", id, Required{"case id, the name of the case directory"});
    TruthView t{truth};
    v("truth", t, Required{"the leader's pose (its initial pose when it moves)"});
    v("environment", environment, Required{"free-form mapping: water, temperature, current, faults, ... (or null)"});
    StreamView cam{camera, "index", "frames", nullptr};
    v("camera", cam, Required{"the frame index and its number of frames"});
    v("acoustic", acoustic, Required{"the ranger CSV and its number of rows"});
    StreamView pr{pressure, "file", "rows", &still_rows};
    v("pressure", pr, Required{"the pressure CSV, its rows and its still-water rows"});
    v("truth_series", truth_series, "the truth CSV and its rows (moving leader)");
  }

  /// `truth:` of case.yaml, a view onto a GroundTruth.
  struct TruthView {
    GroundTruth& truth;
    template <class V>
    void fields(V& v) {
      using config::Required;
      v("x_m", truth.x_m, Required{"lateral position [m]"});
      v("y_m", truth.y_m, Required{"forward position [m]"});
      v("heading_rad", truth.heading_rad, Required{"heading, from +y toward -x [rad]"});
      v("direction", truth.direction, Required{"action: L, S or R"});
    }
  };
  /// A stream section whose keys are not file and rows (camera) or that has more (pressure):
  /// a view onto a CaseStream with its keys' names.
  struct StreamView {
    CaseStream& stream;
    const char* file_key;
    const char* rows_key;
    std::optional<std::uint64_t>* still_rows;  ///< pressure only
    template <class V>
    void fields(V& v) {
      using config::Required;
      v(file_key, stream.file, Required{"file name in the case directory"});
      v(rows_key, stream.rows, Required{"number of data rows"});
      if (still_rows) v("still_rows", *still_rows, Required{"rows of the still-water segment"});
    }
  };
};

/// The YAML of `c` as the writer puts it in case.yaml (no truth_series key when it has none).
YAML::Node case_yaml_node(const CaseYaml& c);

/// What read_case_yaml found in a case.yaml.
struct CaseYamlRead {
  bool read = false;  ///< the file exists and is a YAML mapping (its keys may still have problems)
  CaseYaml yaml;      ///< what could be read; fields with a problem keep their defaults or stay empty
  /// Lines (1-based; 0 when absent) of the sections, for messages that cite the declared counts.
  int camera_line = 0, acoustic_line = 0, pressure_line = 0, truth_series_line = 0;
  bool has_truth_series = false;  ///< a truth_series mapping is present
  /// Every problem (syntax, unknown key, wrong type, missing key, invalid value, an id that is
  /// not the directory's), each with the file, line and key path.
  std::vector<DataProblem> problems;
};

/// Reads the case.yaml at `path` of case `id`.
CaseYamlRead read_case_yaml(const std::string& path, const std::string& id);

}  // namespace trifuse::data::detail
