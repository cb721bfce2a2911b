#include "trifuse/core/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "trifuse/core/error.hpp"

namespace trifuse {

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

namespace {

std::string errno_text() { return std::strerror(errno); }

// Writes all of `content` to the open descriptor, then flushes it to the device. Returns "" or
// what failed (a full disk is "No space left on device"), so the caller can name the file.
std::string write_all_and_sync(int fd, const std::string& content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "write failed after " + std::to_string(done) + " of " + std::to_string(content.size()) + " bytes: " + errno_text();
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return "fsync failed: " + errno_text();
  return "";
}

// Makes a rename in `dir` durable (power loss after the rename keeps the new file).
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

void remove_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size(), name.find('.', prefix.size()) - prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (fs::exists("/proc/" + pid, ec)) continue;  // its writer still runs
    fs::remove(entry.path(), ec);
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string tmp = temporary_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw DataError(path + ": cannot write (" + tmp + ": " + errno_text() + ")");
  std::string failure = write_all_and_sync(fd, content);
  if (::close(fd) != 0 && failure.empty()) failure = "close failed: " + errno_text();
  if (!failure.empty()) {
    fs::remove(tmp, ec);
    throw DataError(path + ": cannot write (" + failure + "); the previous file, if any, is unchanged");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw DataError(path + ": cannot replace (" + why + ")");
  }
  sync_directory(target.parent_path());
}

void restore_interrupted_replace(const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path dst(target);
  const fs::path old(target + ".old");
  std::error_code ec;
  if (fs::exists(dst) || !fs::exists(old)) return;
  fs::rename(old, dst, ec);
  if (ec) throw DataError(old.string() + ": cannot restore to " + target + " (" + ec.message() + ")");
}

void replace_directory(const std::string& staging, const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path dst(target);
  const fs::path old(target + ".old");
  std::error_code ec;
  restore_interrupted_replace(target);
  fs::remove_all(old, ec);
  if (fs::exists(dst)) {
    fs::rename(dst, old, ec);
    if (ec) throw DataError(target + ": cannot move aside to " + old.string() + " (" + ec.message() + ")");
  }
  fs::rename(staging, dst, ec);
  if (ec) {
    std::error_code ec2;
    if (fs::exists(old)) fs::rename(old, dst, ec2);
    throw DataError(staging + ": cannot rename to " + target + " (" + ec.message() + ")");
  }
  fs::remove_all(old, ec);
}

}  // namespace trifuse
