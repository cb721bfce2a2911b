// Checkpoint: one file (LibTorch archive) holding everything a trained network needs and
// everything a resumed run needs: the architecture config beside the weights (so a mismatch is
// caught and named), the recipe, the epoch reached, the optimizer's state, the best weights so
// far (early stopping), the per-epoch history and the residual calibration. Written atomically
// (temporary file, then rename): a crash or SIGKILL at any point leaves the previous checkpoint.
// Private to src/learned.
#pragma once

#include <string>

#include <torch/optim.h>
#include <torch/serialize/input-archive.h>

#include "learned/network.hpp"

namespace trifuse::learned {

inline constexpr const char* kCheckpointFormat = "trifuse.checkpoint/1";

/// What a checkpoint says besides the tensors.
struct CheckpointMeta {
  std::string network_yaml;      ///< the architecture (NetworkConfig) the weights belong to
  std::string train_yaml;        ///< the recipe (TrainOptions)
  std::string data_key;          ///< what it was trained on (training split and preprocessing)
  int epochs_done = 0;
  int best_epoch = 0;            ///< epoch of the best validation loss (0: none yet)
  double best_val_loss = 0.0;
  bool finished = false;         ///< training ended (all epochs, or early stopping)
  std::string history_json;      ///< per-epoch records, a JSON array
  std::string calibration_yaml;  ///< ResidualCalibration (set once finished)
};

/// Writes `net`'s weights (and the best weights and optimizer state when given) atomically.
/// Throws DataError naming the path when it cannot be written.
void save_checkpoint(const std::string& path, const CheckpointMeta& meta, TrimodalNet& net,
                     TrimodalNet* best, const torch::optim::Optimizer* optimizer);

/// A checkpoint file read and checked (every record's CRC-32) once: its metadata at once, its
/// weights on demand. The constructor throws ModelError naming the path when the file is
/// missing, not a trifuse checkpoint, or truncated.
class CheckpointFile {
 public:
  explicit CheckpointFile(const std::string& path);
  const std::string& path() const { return path_; }
  const CheckpointMeta& meta() const { return meta_; }
  /// Loads the weights into `net` (its architecture must be the checkpoint's: call
  /// check_architecture first), and the best weights and optimizer state when asked and
  /// present. Throws ModelError naming the path.
  void load_weights(TrimodalNet& net, TrimodalNet* best, torch::optim::Optimizer* optimizer);

 private:
  std::string path_;
  torch::serialize::InputArchive archive_;
  CheckpointMeta meta_;
};

/// CheckpointFile(path).meta().
CheckpointMeta read_checkpoint_meta(const std::string& path);

/// Throws ModelError naming both sources and the first differing key when the architecture of
/// `meta` (from `checkpoint_path`) is not `cfg` (from `config_source`).
void check_architecture(const CheckpointMeta& meta, const std::string& checkpoint_path, const NetworkConfig& cfg,
                        const std::string& config_source);

/// The architecture as the YAML text a checkpoint stores.
std::string network_yaml(const NetworkConfig& cfg);

}  // namespace trifuse::learned
