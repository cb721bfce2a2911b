#include "trifuse/eval/dataset_cache.hpp"

#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "trifuse/core/build_info.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/data/dataset_reader.hpp"
#include "trifuse/eval/simulated_dataset.hpp"
#include "trifuse/sim/simulator.hpp"

namespace trifuse::eval {

namespace fs = std::filesystem;

std::string content_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string resolve_dataset(const ExperimentConfig& experiment, const std::string& name, const DatasetSpec& spec,
                            const DatasetCacheOptions& options,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!spec.dir.empty()) {
    const std::string dir = experiment.resolve_path(spec.dir);
    if (!fs::exists(fs::path(dir) / "dataset.yaml"))
      throw DataError(experiment.source + ": datasets." + name + ".dir: " + dir + " holds no dataset.yaml");
    return dir;
  }
  const std::string config_path = experiment.resolve_path(spec.simulate);
  if (!fs::exists(config_path))
    throw ConfigError({experiment.source + ": datasets." + name + ".simulate: no such file " + config_path});
  const sim::SimConfig config = sim::SimConfig::load(config_path, spec.set);
  // The key is what shapes the bytes: the resolved config and the library version.
  const std::string key = config::dump(generator_config(config)) + "\ntrifuse " + build_info::kVersion;
  const fs::path dir = fs::path(options.cache_dir) / (name + "-" + content_hash(key));
  if (!options.refresh && fs::exists(dir / "dataset.yaml")) {
    const data::DatasetReader reader(dir.string());
    if (reader.header().created_by != data::DatasetHeader::default_created_by())
      spdlog::warn("dataset {} comes from the cache, written by {} (this is {}); `--refresh` simulates it anew",
                   dir.string(), reader.header().created_by, data::DatasetHeader::default_created_by());
    else
      spdlog::info("dataset {}: cached at {}", name, dir.string());
    return dir.string();
  }
  spdlog::info("dataset {}: simulating {} into {}", name, config_path, dir.string());
  fs::create_directories(dir.parent_path());
  const sim::Simulator simulator(config);
  SimulateDatasetOptions so;
  so.overwrite = true;
  so.threads = options.threads;
  simulate_dataset(simulator, dir.string(), so, progress);
  return dir.string();
}

}  // namespace trifuse::eval
