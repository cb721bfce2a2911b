// Integrity of a checkpoint file: a LibTorch archive is a zip of stored (uncompressed) records,
// each with its CRC-32 in the central directory, but LibTorch 1.13 does not verify them on
// load, so a flipped bit in a weight loads silently as another weight. This walks the central
// directory and checks every record's CRC-32. Private to src/learned.
#pragma once

#include <string>

namespace trifuse::learned {

/// "" when every record of the zip in `bytes` matches its CRC-32 (or the archive is zip64, which
/// this does not parse); otherwise what is wrong, naming the record. A `bytes` that is not a
/// zip at all is left to the archive reader's own error.
std::string zip_integrity_problem(const std::string& bytes);

}  // namespace trifuse::learned
