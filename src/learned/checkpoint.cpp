#include "learned/checkpoint.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <torch/serialize.h>
#include <yaml-cpp/yaml.h>

#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "learned/zip_integrity.hpp"

namespace trifuse::learned {

namespace {

void put(torch::serialize::OutputArchive& a, const std::string& key, const std::string& v) { a.write("meta/" + key, c10::IValue(v)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, std::int64_t v) { a.write("meta/" + key, c10::IValue(v)); }
void put(torch::serialize::OutputArchive& a, const std::string& key, double v) { a.write("meta/" + key, c10::IValue(v)); }

c10::IValue get(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read("meta/" + key, v)) throw ModelError(path + ": not a trifuse checkpoint (no meta/" + key + ")");
  return v;
}

// The first key (dotted path) whose value differs between two YAML trees, or "".
std::string first_difference(const YAML::Node& a, const YAML::Node& b, const std::string& prefix) {
  if (a.IsMap() && b.IsMap()) {
    for (const auto& kv : a) {
      const std::string k = kv.first.as<std::string>();
      const std::string d = first_difference(kv.second, b[k], prefix.empty() ? k : prefix + "." + k);
      if (!d.empty()) return d;
    }
    for (const auto& kv : b)
      if (!a[kv.first.as<std::string>()]) return prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    return "";
  }
  if (a.IsSequence() && b.IsSequence()) {
    if (a.size() != b.size()) return prefix + " (length " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")";
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], prefix + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (!a.IsDefined() || !b.IsDefined() || a.Type() != b.Type()) return prefix.empty() ? "(root)" : prefix;
  if (a.IsScalar() && a.Scalar() != b.Scalar()) return prefix + " (" + a.Scalar() + " vs " + b.Scalar() + ")";
  return "";
}

// LibTorch's message without the C++ backtrace it appends (c10::Error), on one line.
std::string torch_message(const std::exception& e) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  std::string m = c10 ? c10->what_without_backtrace() : e.what();
  m = m.substr(0, m.find('\n'));
  return m.size() > 300 ? m.substr(0, 300) + "..." : m;
}

// Reads the whole file, checks every record's CRC-32 (LibTorch does not), and opens it.
torch::serialize::InputArchive open_archive(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ModelError(path + ": no such checkpoint file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in && !in.eof()) throw ModelError(path + ": cannot read the checkpoint");
  const std::string content = bytes.str();
  if (content.empty()) throw ModelError(path + ": not a readable checkpoint: the file is empty");
  if (const std::string problem = zip_integrity_problem(content); !problem.empty())
    throw ModelError(path + ": not a readable checkpoint: " + problem);
  torch::serialize::InputArchive a;
  try {
    std::istringstream stream(content);
    a.load_from(stream);
  } catch (const std::exception& e) {
    throw ModelError(path + ": not a readable checkpoint (truncated or another format): " + torch_message(e));
  }
  return a;
}

}  // namespace

std::string network_yaml(const NetworkConfig& cfg) { return config::dump(config::to_yaml(cfg)); }

void save_checkpoint(const std::string& path, const CheckpointMeta& m, TrimodalNet& net, TrimodalNet* best,
                     const torch::optim::Optimizer* optimizer) {
  torch::serialize::OutputArchive a;
  put(a, "format", std::string(kCheckpointFormat));
  put(a, "network_yaml", m.network_yaml);
  put(a, "train_yaml", m.train_yaml);
  put(a, "data_key", m.data_key);
  put(a, "epochs_done", std::int64_t{m.epochs_done});
  put(a, "best_epoch", std::int64_t{m.best_epoch});
  put(a, "best_val_loss", m.best_val_loss);
  put(a, "finished", std::int64_t{m.finished ? 1 : 0});
  put(a, "history_json", m.history_json);
  put(a, "calibration_yaml", m.calibration_yaml);
  torch::serialize::OutputArchive model;
  net->save(model);
  a.write("model", model);
  if (best) {
    torch::serialize::OutputArchive b;
    (*best)->save(b);
    a.write("best_model", b);
  }
  if (optimizer) {
    torch::serialize::OutputArchive o;
    optimizer->save(o);
    a.write("optimizer", o);
  }
  const std::filesystem::path target(path);
  std::error_code dir_error;
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), dir_error);
  if (dir_error) throw DataError(path + ": cannot create the checkpoint's directory: " + dir_error.message());
  // Serialized in memory, then written by write_file_atomically: every write's error checked
  // (a full disk names the file and ENOSPC), fsync'ed before the rename, so a power loss after
  // it cannot leave an empty checkpoint, and nothing of LibTorch's file handling to trust.
  std::ostringstream bytes;
  try {
    a.save_to(bytes);
  } catch (const std::exception& e) {
    throw DataError(path + ": cannot serialize the checkpoint: " + torch_message(e));
  }
  remove_stale_temporaries(path);  // a run killed mid-write left its partial temporary file
  write_file_atomically(path, bytes.str());
}

CheckpointFile::CheckpointFile(const std::string& path) : path_(path), archive_(open_archive(path)) {
  auto& a = archive_;
  if (get(a, "format", path).toStringRef() != kCheckpointFormat)
    throw ModelError(path + ": checkpoint format " + get(a, "format", path).toStringRef() + ", expected " + kCheckpointFormat);
  meta_.network_yaml = get(a, "network_yaml", path).toStringRef();
  meta_.train_yaml = get(a, "train_yaml", path).toStringRef();
  meta_.data_key = get(a, "data_key", path).toStringRef();
  meta_.epochs_done = static_cast<int>(get(a, "epochs_done", path).toInt());
  meta_.best_epoch = static_cast<int>(get(a, "best_epoch", path).toInt());
  meta_.best_val_loss = get(a, "best_val_loss", path).toDouble();
  meta_.finished = get(a, "finished", path).toInt() != 0;
  meta_.history_json = get(a, "history_json", path).toStringRef();
  meta_.calibration_yaml = get(a, "calibration_yaml", path).toStringRef();
}

void CheckpointFile::load_weights(TrimodalNet& net, TrimodalNet* best, torch::optim::Optimizer* optimizer) {
  try {
    torch::serialize::InputArchive model;
    archive_.read("model", model);
    net->load(model);
    torch::serialize::InputArchive sub;
    if (best && archive_.try_read("best_model", sub)) (*best)->load(sub);
    torch::serialize::InputArchive o;
    if (optimizer && archive_.try_read("optimizer", o)) optimizer->load(o);
  } catch (const trifuse::Error&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(path_ + ": the weights do not load: " + torch_message(e));
  }
}

CheckpointMeta read_checkpoint_meta(const std::string& path) { return CheckpointFile(path).meta(); }

void check_architecture(const CheckpointMeta& meta, const std::string& checkpoint_path, const NetworkConfig& cfg,
                        const std::string& config_source) {
  const YAML::Node stored = YAML::Load(meta.network_yaml);
  const YAML::Node given = YAML::Load(network_yaml(cfg));
  const std::string diff = first_difference(stored, given, "");
  if (!diff.empty())
    throw ModelError("the architecture of checkpoint " + checkpoint_path + " is not the one of " + config_source +
                     ": they differ at " + diff + " (checkpoint vs config)");
}

}  // namespace trifuse::learned
