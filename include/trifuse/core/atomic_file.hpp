// Atomic file output: write to a temporary file beside the target, then rename over it, so a
// crash or an error never leaves a half-written file where a good one was.
#pragma once

#include <string>

namespace trifuse {

/// Writes `content` to `path` atomically. Throws DataError naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

/// Puts the complete directory `staging` in the place of `target` (which may exist): `target`
/// is moved to `target.old`, `staging` renamed to `target`, then `target.old` removed. A crash
/// at any point leaves either the old or the new directory in place: when `target` is missing
/// and `target.old` exists (a crash between the two renames), the old one is restored first.
/// Throws DataError naming the paths on failure.
void replace_directory(const std::string& staging, const std::string& target);

/// When a replace_directory() of `target` was interrupted between its two renames (`target`
/// missing, `target.old` present), moves `target.old` back. Call before long work that will
/// replace `target`, so the old directory is in place should that work fail too.
void restore_interrupted_replace(const std::string& target);

/// Removes the temporary files of `path` (temporary_path_for's) left by processes that no longer
/// run: a writer killed mid-write leaves its partial temporary file, never a partial `path`.
/// Those of live processes (another writer now) are kept. Errors are ignored.
void remove_stale_temporaries(const std::string& path);

/// A unique temporary path beside `path` (same directory, so rename() is atomic).
std::string temporary_path_for(const std::string& path);

}  // namespace trifuse
