// DatasetHeader: what dataset.yaml says about a whole dataset: its format, who wrote it, the
// seed and fully resolved generating config, the sensor rig, the image encoding and its cases.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "trifuse/core/problem.hpp"
#include "trifuse/core/sensor_rig.hpp"
#include "trifuse/data/image_format.hpp"

namespace trifuse::data {

/// The contents of DIR/dataset.yaml (see docs/dataset-format.md).
struct DatasetHeader {
  /// The only format this version reads and writes.
  static constexpr const char* kFormat = "trifuse.dataset/1";

  std::string format = kFormat;
  std::string created_by = default_created_by();  ///< "trifuse <version> (<git rev>)"
  std::uint64_t seed = 0;
  /// The fully resolved config that generated the data; null for recorded data. Note that
  /// YAML::Node has reference semantics: copies of a header share this node.
  YAML::Node generator = YAML::Node(YAML::NodeType::Null);
  SensorRig rig = SensorRig::paper_default();
  ImageFormat image_format = ImageFormat::kJpeg;
  int jpeg_quality = 90;  ///< 0..100, used when image_format is jpeg
  std::vector<std::string> cases;  ///< case ids, in dataset order

  /// "trifuse <version> (<git revision>)" of this build.
  static std::string default_created_by();
  /// Reads a header from the parsed dataset.yaml; ConfigError names `source`, line and key.
  static DatasetHeader from_yaml(const YAML::Node& node, const std::string& source);
  YAML::Node to_yaml() const;

  std::vector<Problem> validate() const;

  /// The `images:` section of dataset.yaml, a view onto the header's own members.
  struct ImagesSection {
    ImageFormat& format;
    int& jpeg_quality;
    template <class V>
    void fields(V& v) {
      v("format", format, "jpeg or png");
      v("jpeg_quality", jpeg_quality, "JPEG quality 0..100");
    }
  };

  template <class V>
  void fields(V& v) {
    v("format", format, "dataset format tag, trifuse.dataset/1");
    v("created_by", created_by, "trifuse version and git revision that wrote the dataset");
    v("seed", seed, "seed of every random draw of the generator");
    v("generator", generator, "fully resolved generating config (null for recorded data)");
    v("rig", rig, "the sensor rig the data was taken with");
    ImagesSection images{image_format, jpeg_quality};
    v("images", images, "image encoding");
    v("cases", cases, "case ids in dataset order");
  }
};

/// True when `id` can name a case directory: non-empty, only [A-Za-z0-9_.-], not starting
/// with '.', not ending in ".partial".
bool is_valid_case_id(const std::string& id);

}  // namespace trifuse::data
