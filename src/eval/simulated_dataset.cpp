#include "trifuse/eval/simulated_dataset.hpp"

#include <filesystem>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_writer.hpp"

namespace trifuse::eval {

namespace fs = std::filesystem;

YAML::Node generator_config(const sim::SimConfig& config) {
  YAML::Node resolved = config.to_yaml();
  resolved.remove("threads");
  return resolved;
}

data::DatasetHeader dataset_header(const sim::Simulator& simulator) {
  const sim::SimConfig& config = simulator.config();
  data::DatasetHeader header;
  header.seed = config.seed;
  header.generator = generator_config(config);
  header.rig = config.rig;
  header.rig.camera.intrinsics = config.rig.camera.intrinsics.scaled_to(config.camera.width_px, config.camera.height_px);
  header.image_format = config.output.image_format == "png" ? data::ImageFormat::kPng : data::ImageFormat::kJpeg;
  header.jpeg_quality = config.output.jpeg_quality;
  for (const auto& c : simulator.cases()) header.cases.push_back(c.id);
  return header;
}

void simulate_dataset(const sim::Simulator& simulator, const std::string& dir, const SimulateDatasetOptions& options,
                      const sim::Simulator::Progress& progress) {
  fs::path out = fs::path(dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // "data/quick/" names "data/quick"
  restore_interrupted_replace(out.string());  // an earlier run that died mid-swap left it at .old
  if (fs::exists(out) && !fs::is_empty(out) && !options.overwrite)
    throw DataError(dir + ": exists and is not empty (use --overwrite to replace it once the new dataset is complete)");
  const fs::path staging = out.string() + ".partial";
  std::error_code ec;
  fs::remove_all(staging, ec);
  {
    data::DatasetWriter writer(staging.string(), dataset_header(simulator));
    simulator.run([&](const CaseHeader& h) { return writer.begin_case(h); }, progress, options.threads);
    writer.finish();
  }
  replace_directory(staging.string(), out.string());
}

}  // namespace trifuse::eval
