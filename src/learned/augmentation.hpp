// Training-time augmentation that keeps the geometry (TrainOptions::augment): photometric gain and
// contrast, pixel noise, blur and turbidity on the RGB channels; jitter of the ranges behind the
// heatmap, which is rebuilt by the same OAFM as inference; noise on the pressure window. Nothing
// moves the target in the image: the camera is fixed, so a shift would break the label. Private.
#pragma once

#include <cstdint>

#include "trifuse/learned/sample_cache.hpp"
#include "trifuse/learned/sample_preprocessor.hpp"
#include "trifuse/learned/train_options.hpp"

namespace trifuse::learned {

/// Augments batch `b` (assembled from `cache`) in place. The draws depend only on `seed` and the
/// samples' cache indices, so an epoch is the same however it is resumed or threaded.
void augment_batch(BatchBuffers& b, const SampleCache& cache, const SamplePreprocessor& pre,
                   const AugmentOptions& options, std::uint64_t seed);

}  // namespace trifuse::learned
