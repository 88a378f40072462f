#include "syncseg/tools/run/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/temporaries.hpp"

namespace fs = std::filesystem;

namespace syncseg::tools {
namespace {

constexpr char kMagic[16] = {'S', 'Y', 'N', 'C', 'S', 'E', 'G', '-', 'S', 'I', 'M', '-', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 3;  // 2: Counters gained held_pair; 3: the frame names its kind

void write_all(int fd, const char* data, std::size_t size, const fs::path& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw RunError(fmt::format("cannot write checkpoint {}: {}", path.string(), std::strerror(errno)));
    }
    data += n;
    size -= std::size_t(n);
  }
}

const char* subcommand_of(std::uint32_t kind) noexcept {
  switch (kind) {
    case std::uint32_t(CheckpointKind::Simulate): return "simulate";
    case std::uint32_t(CheckpointKind::PhaseDiagram): return "phase-diagram";
    case std::uint32_t(CheckpointKind::Python): return "the Python module's Simulation.save_checkpoint";
    default: return nullptr;
  }
}

// The frame's head: magic, format version, kind (then the payload's length).
constexpr std::size_t kHeadMagicVersionKind = sizeof kMagic + 2 * sizeof(std::uint32_t);

struct FrameHead {
  bool magic = false;  ///< the bytes start as a syncseg checkpoint
  std::uint32_t version = 0, kind = 0;
};

// What the first kHeadMagicVersionKind bytes of a checkpoint say (magic false if fewer).
FrameHead read_head(std::string_view bytes) noexcept {
  FrameHead h;
  if (bytes.size() < kHeadMagicVersionKind || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return h;
  h.magic = true;
  std::memcpy(&h.version, bytes.data() + sizeof kMagic, sizeof h.version);
  std::memcpy(&h.kind, bytes.data() + sizeof kMagic + sizeof h.version, sizeof h.kind);
  return h;
}

}  // namespace

void BinaryWriter::put_beads(const std::vector<edmd::Simulation::BeadView>& beads) {
  put(std::uint64_t(beads.size()));
  for (const auto& b : beads) {
    put(b.x), put(b.y), put(b.z), put(b.vx), put(b.vy), put(b.vz);
    put(b.id), put(b.species), put(std::uint8_t(b.motion));
  }
}

std::vector<edmd::Simulation::BeadView> BinaryReader::get_beads() {
  const auto n = get<std::uint64_t>();
  std::vector<edmd::Simulation::BeadView> beads;
  // Grown as read, not sized from the count: a corrupt count ends as "truncated" at the
  // end of the bytes instead of allocating for it.
  beads.reserve(std::size_t(std::min<std::uint64_t>(n, std::uint64_t(1) << 16)));
  for (std::uint64_t k = 0; k < n; ++k) {
    edmd::Simulation::BeadView b;
    b.x = get<double>(), b.y = get<double>(), b.z = get<double>();
    b.vx = get<double>(), b.vy = get<double>(), b.vz = get<double>();
    b.id = get<std::uint32_t>();
    b.species = get<std::uint8_t>();
    b.motion = edmd::Motion(get<std::uint8_t>());
    beads.push_back(b);
  }
  return beads;
}

void write_checkpoint_file(const fs::path& path, CheckpointKind kind, const std::string& payload) {
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create checkpoint directory {}: {}", dir.string(), ec.message()));
  const fs::path tmp = dir / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());

  BinaryWriter head;
  for (const char c : kMagic) head.put(c);
  head.put(kVersion);
  head.put(std::uint32_t(kind));
  head.put(std::uint64_t(payload.size()));
  BinaryWriter tail;
  tail.put(fnv1a(payload));

  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError(fmt::format("cannot write checkpoint {}: {}", tmp.string(), std::strerror(errno)));
  try {
    write_all(fd, head.bytes().data(), head.bytes().size(), tmp);
    write_all(fd, payload.data(), payload.size(), tmp);
    write_all(fd, tail.bytes().data(), tail.bytes().size(), tmp);
    if (::fsync(fd) != 0) throw RunError(fmt::format("cannot sync checkpoint {}: {}", tmp.string(), std::strerror(errno)));
  } catch (...) {
    ::close(fd);
    fs::remove(tmp, ec);
    throw;
  }
  // Each failure's cause is taken before the clean-up, whose own calls would overwrite it
  // (a rename refused, then the temporary removed, read "Success").
  if (::close(fd) != 0) {
    const int cause = errno;
    fs::remove(tmp, ec);
    throw RunError(fmt::format("cannot write checkpoint {}: {}", tmp.string(), std::strerror(cause)));
  }
  std::error_code renamed;
  fs::rename(tmp, path, renamed);
  if (renamed) {
    fs::remove(tmp, ec);
    throw RunError(fmt::format("cannot move checkpoint into place at {}: {}", path.string(), renamed.message()));
  }
  // The rename itself reaches the disk with the directory.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_checkpoint_file(const fs::path& path, CheckpointKind kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("{}: no checkpoint to resume ({}); run without --resume to start afresh", path.string(),
                                 std::strerror(errno)));
  std::ostringstream all;
  all << in.rdbuf();
  const std::string bytes = all.str();
  const std::size_t head = kHeadMagicVersionKind + sizeof(std::uint64_t);
  auto damaged = [&](const std::string& why) {
    return InputError(fmt::format("{}: not a usable checkpoint ({}); run without --resume to start afresh",
                                  path.string(), why));
  };
  const FrameHead frame = read_head(bytes);
  if (!frame.magic || bytes.size() < head + sizeof(std::uint64_t)) throw damaged("not a syncseg checkpoint");
  if (frame.version != kVersion)
    throw damaged(fmt::format("format version {}, this program reads {}", frame.version, kVersion));
  if (frame.kind != std::uint32_t(kind)) {
    const char* writer = subcommand_of(frame.kind);
    if (!writer) throw damaged(fmt::format("unknown kind {}", frame.kind));
    // Starting afresh there would replace the other subcommand's checkpoint: point elsewhere.
    throw InputError(fmt::format("{}: not a usable checkpoint (written by `syncseg {}`, not `syncseg {}`); give this "
                                 "run another run.checkpoint or --out",
                                 path.string(), writer, subcommand_of(std::uint32_t(kind))));
  }
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + kHeadMagicVersionKind, sizeof size);
  const std::size_t held = bytes.size() - head - sizeof(std::uint64_t);  // the payload's room
  const auto bytes_text = [](std::uint64_t n) { return fmt::format("{} byte{}", n, n == 1 ? "" : "s"); };
  if (size > held) throw damaged("truncated: " + bytes_text(size - held) + " short");
  if (size < held) throw damaged(bytes_text(held - size) + " more than it was written with, after its end");
  std::string payload = bytes.substr(head, size);
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + head + size, sizeof checksum);
  if (checksum != fnv1a(payload)) throw damaged("checksum mismatch");
  return payload;
}

void note_checkpoint_replaced(const fs::path& path, CheckpointKind kind, std::string_view resume_hint) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  std::ifstream in(path, std::ios::binary);
  char bytes[kHeadMagicVersionKind] = {};
  in.read(bytes, sizeof bytes);
  const FrameHead frame = read_head(std::string_view(bytes, std::size_t(in.gcount())));
  if (frame.magic && frame.version == kVersion && frame.kind != std::uint32_t(kind) && subcommand_of(frame.kind))
    throw InputError(fmt::format("{}: holds a `syncseg {}` checkpoint; refusing to replace it: give this run another "
                                 "run.checkpoint or --out, or remove the file",
                                 path.string(), subcommand_of(frame.kind)));
  std::cerr << fmt::format("note: {} exists; starting afresh (it will be replaced; {})\n", path.string(), resume_hint);
}

void remove_checkpoint_temporaries(const fs::path& path) noexcept {
  std::error_code ec;
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::string prefix = ".";  // appended, not "." + name + ...: GCC 12 warns falsely (-Wrestrict) on that
  prefix += path.filename().string();
  prefix += ".tmp-";
  std::vector<fs::path> removable;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    // Another run's temporary is its checkpoint being written: it is left alone.
    const TemporaryOwner owner = temporary_owner(name);
    if (owner == TemporaryOwner::ThisProcess || owner == TemporaryOwner::Gone) removable.push_back(it->path());
  }
  for (const auto& p : removable) fs::remove(p, ec);
}

std::string fingerprint_difference(const std::string& saved, const std::string& now) {
  const auto a = split(saved, '\n'), b = split(now, '\n');
  auto key_of = [](const std::string& line) { return line.substr(0, line.find(" = ")); };
  for (const auto& line : a) {
    if (line.empty()) continue;
    const std::string key = key_of(line);
    std::string other;
    for (const auto& l : b)
      if (key_of(l) == key) other = l;
    if (other.empty()) return fmt::format("{} there, absent now", line);
    if (other != line)
      return fmt::format("{} there, {} now", line, other.substr(key.size() + 3).empty() ? "\"\"" : other.substr(key.size() + 3));
  }
  for (const auto& line : b)
    if (!line.empty() && saved.find(key_of(line) + " = ") == std::string::npos) return fmt::format("{} now, absent there", line);
  return "they differ";
}

}  // namespace syncseg::tools
