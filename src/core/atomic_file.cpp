#include "trifuse/core/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <unistd.h>

#include "trifuse/core/error.hpp"

namespace trifuse {

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw DataError(path + ": cannot write (" + std::strerror(errno) + ")");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw DataError(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw DataError(path + ": cannot replace (" + ec.message() + ")");
  }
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
