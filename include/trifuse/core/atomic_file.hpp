// Atomic file output: write to a temporary file beside the target, then rename over it, so a
// crash or an error never leaves a half-written file where a good one was.
#pragma once

#include <string>

namespace trifuse {

/// Writes `content` to `path` atomically. Throws DataError naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

/// A unique temporary path beside `path` (same directory, so rename() is atomic).
std::string temporary_path_for(const std::string& path);

}  // namespace trifuse
