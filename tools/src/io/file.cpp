#include "syncseg/tools/io/file.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"

namespace syncseg::tools {
namespace {

[[noreturn]] void fail_write(const std::filesystem::path& path, int error) {
  throw RunError(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)));
}

// The PNG specification's CRC-32 (ISO 3309), over a chunk's type and data.
std::uint32_t png_crc(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char byte : bytes) c = table[(c ^ std::uint8_t(byte)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t big_endian_32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | std::uint8_t(bytes[at + i]);
  return v;
}

bool is_chunk_type(std::string_view type) {
  for (const char c : type)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) return false;
  return true;
}

bool ends_with_marker(std::string_view bytes, std::string_view marker, std::size_t within) {
  const std::size_t tail = std::min(bytes.size(), within);
  return bytes.substr(bytes.size() - tail).find(marker) != std::string_view::npos;
}

}  // namespace

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_write(path, errno);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;  // a write of nothing: no room for one byte
      ::close(fd);
      fail_write(path, error);
    }
    bytes.remove_prefix(std::size_t(n));
  }
  if (::close(fd) != 0) fail_write(path, errno);
}

std::optional<std::string> png_defect(std::string_view bytes) {
  static constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  static constexpr std::uint32_t kMaxChunkLength = 0x7FFFFFFFu;  // the PNG specification's limit, 2^31 - 1
  constexpr std::size_t kChunkOverhead = 12;                      // length, type, CRC
  if (bytes.size() < kSignature.size() || bytes.substr(0, kSignature.size()) != kSignature)
    return bytes.size() < kSignature.size() ? fmt::format("{} bytes, shorter than the PNG signature", bytes.size())
                                            : std::string("no PNG signature");
  std::size_t at = kSignature.size();
  while (true) {
    if (at == bytes.size()) return fmt::format("ends at byte {} without an IEND chunk", at);
    if (bytes.size() - at < 8) return fmt::format("cut inside a chunk header at byte {}", bytes.size());
    const std::uint32_t length = big_endian_32(bytes, at);
    const std::string_view type = bytes.substr(at + 4, 4);
    if (!is_chunk_type(type)) return fmt::format("no chunk type at byte {} (a chunk length that is wrong)", at + 4);
    if (length > kMaxChunkLength)
      return fmt::format("chunk {} at byte {} has length {}, beyond the PNG limit 2^31 - 1", type, at, length);
    if (bytes.size() - at - 8 < std::uint64_t(length) + 4)
      return fmt::format("cut inside chunk {} at byte {} (the chunk of {} bytes starts at byte {})", type,
                         bytes.size(), length, at);
    const std::uint32_t stored_crc = big_endian_32(bytes, at + 8 + length);
    if (png_crc(bytes.substr(at + 4, 4 + length)) != stored_crc)
      return fmt::format("chunk {} at byte {} fails its CRC", type, at);
    at += kChunkOverhead + length;
    if (type == "IEND") {
      if (at != bytes.size()) return fmt::format("{} bytes after the IEND chunk", bytes.size() - at);
      return std::nullopt;
    }
  }
}

std::optional<std::string> figure_defect(const std::filesystem::path& path) {
  // The end markers of the text-ended formats stand within their last lines.
  constexpr std::size_t kEndMarkerWithin = 1024;
  std::ifstream in(path, std::ios::binary);
  if (!in) return fmt::format("cannot be read: {}", std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  // By its first bytes, not its name: a batch's temporary ends in ".tmp-<pid>".
  const auto unless_ends_with = [&](std::string_view marker) -> std::optional<std::string> {
    if (ends_with_marker(bytes, marker, kEndMarkerWithin)) return std::nullopt;
    return fmt::format("no {} at its end", marker);
  };
  if (bytes.starts_with("%PDF-")) return unless_ends_with("%%EOF");
  if (bytes.starts_with("<?xml") || bytes.starts_with("<svg")) return unless_ends_with("</svg>");
  return png_defect(bytes);
}

std::optional<std::string> write_failure_cause(const std::filesystem::path& directory, std::uintmax_t size) {
  // A write that failed for want of room leaves less than one write buffer (stdio's,
  // libpng's: a few KiB) free; 64 KiB is well above that and far below a working disk's room.
  constexpr std::uint64_t kFullBelowBytes = 64 * 1024;
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && size >= limit.rlim_cur)
    return std::string(std::strerror(EFBIG));
  struct statvfs fs {};
  if (::statvfs(directory.c_str(), &fs) != 0) return std::nullopt;
  // root may write into the blocks reserved for it, so what is free for root is f_bfree.
  const std::uint64_t blocks = ::geteuid() == 0 ? fs.f_bfree : fs.f_bavail;
  if (blocks * fs.f_frsize < kFullBelowBytes) return std::string(std::strerror(ENOSPC));
  return std::nullopt;
}

}  // namespace syncseg::tools
