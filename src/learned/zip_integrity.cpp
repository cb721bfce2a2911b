#include "learned/zip_integrity.hpp"

#include <array>
#include <cstdint>

namespace trifuse::learned {

namespace {

constexpr std::uint32_t kEndOfCentralDirectory = 0x06054b50;
constexpr std::uint32_t kCentralDirectoryEntry = 0x02014b50;
constexpr std::uint32_t kLocalHeader = 0x04034b50;

std::uint32_t crc32(const unsigned char* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Little-endian reads that never step outside `s` (a short read yields "").
struct Bytes {
  const std::string& s;
  bool has(std::size_t at, std::size_t n) const { return at <= s.size() && n <= s.size() - at; }
  std::uint32_t u16(std::size_t at) const {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 8;
  }
  std::uint32_t u32(std::size_t at) const { return u16(at) | u16(at + 2) << 16; }
};

}  // namespace

std::string zip_integrity_problem(const std::string& s) {
  const Bytes b{s};
  if (s.size() < 22) return "";
  // The end-of-central-directory record: the last signature within the final 64 kB + 22 bytes.
  std::size_t eocd = std::string::npos;
  const std::size_t lowest = s.size() > 65557 ? s.size() - 65557 : 0;
  for (std::size_t at = s.size() - 22 + 1; at-- > lowest;)
    if (b.u32(at) == kEndOfCentralDirectory) {
      eocd = at;
      break;
    }
  if (eocd == std::string::npos) return "";
  const std::uint32_t entries = b.u16(eocd + 10);
  const std::uint32_t dir_size = b.u32(eocd + 12), dir_offset = b.u32(eocd + 16);
  if (entries == 0xFFFF || dir_offset == 0xFFFFFFFFu) return "";  // zip64
  if (!b.has(dir_offset, dir_size)) return "the central directory lies outside the file (truncated?)";
  std::size_t at = dir_offset;
  for (std::uint32_t k = 0; k < entries; ++k) {
    if (!b.has(at, 46) || b.u32(at) != kCentralDirectoryEntry) return "central directory entry " + std::to_string(k) + " is damaged";
    const std::uint32_t method = b.u16(at + 10), crc = b.u32(at + 16), size = b.u32(at + 20), stored = b.u32(at + 24);
    const std::uint32_t name_len = b.u16(at + 28), extra_len = b.u16(at + 30), comment_len = b.u16(at + 32);
    const std::uint32_t local = b.u32(at + 42);
    if (!b.has(at + 46, name_len)) return "central directory entry " + std::to_string(k) + " is damaged";
    const std::string name = s.substr(at + 46, name_len);
    at += 46 + name_len + extra_len + comment_len;
    if (method != 0 || size != stored || size == 0xFFFFFFFFu) continue;  // only stored records are checked
    if (!b.has(local, 30) || b.u32(local) != kLocalHeader) return "record " + name + ": its header is damaged";
    const std::size_t data = local + 30 + b.u16(local + 26) + b.u16(local + 28);
    if (!b.has(data, size)) return "record " + name + " is cut short (truncated?)";
    if (crc32(reinterpret_cast<const unsigned char*>(s.data() + data), size) != crc)
      return "record " + name + " fails its CRC-32 check (the file is corrupted)";
  }
  return "";
}

}  // namespace trifuse::learned
