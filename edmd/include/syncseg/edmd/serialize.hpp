#pragma once
// The binary serializer of syncseg's checkpoints: BinaryWriter and BinaryReader pack
// trivially copyable values (by their bytes), strings and vectors (each after a uint64
// size), and fnv1a / Fnv1a hash bytes (64-bit FNV-1a), for fingerprints and checksums.
// Self-contained (standard library only), so that every checkpoint of the project (the
// simulator's, its observers', the tools') is written and read by this one header.
//
// The format is little-endian, values as they lie in memory: a checkpoint is read back by
// the build that wrote it or another on the same kind of machine. A big-endian host fails
// to compile rather than write files no little-endian one could read.
//
//   BinaryWriter w;                     // or BinaryWriter w(stream): straight to a stream
//   w.put(std::uint32_t{7});
//   w.put_string("name");
//   w.put_vector(values);
//   BinaryReader r(w.bytes());          // or BinaryReader r(stream)
//   auto seven = r.get<std::uint32_t>();
//
// A short or corrupt input throws std::runtime_error ("checkpoint: truncated", "checkpoint:
// corrupt size"); a reader over bytes refuses a size beyond what is left before allocating.

#include <bit>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace syncseg::edmd {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

/// 64-bit FNV-1a, fed piece by piece.
class Fnv1a {
 public:
  void add_bytes(const void* data, std::size_t size) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < size; ++k) hash_ = (hash_ ^ p[k]) * 0x100000001b3ull;
  }
  std::uint64_t value() const noexcept { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

/// 64-bit FNV-1a of `bytes`.
inline std::uint64_t fnv1a(std::string_view bytes) noexcept {
  Fnv1a h;
  h.add_bytes(bytes.data(), bytes.size());
  return h.value();
}

/// Packs values into its own bytes (bytes(), take()) or straight into a std::ostream
/// (whose state the caller checks).
class BinaryWriter {
 public:
  BinaryWriter() = default;
  explicit BinaryWriter(std::ostream& out) : out_(&out) {}

  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    write(&value, sizeof(T));
  }
  void put_string(std::string_view s) {
    put(std::uint64_t(s.size()));
    write(s.data(), s.size());
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(v.size()));
    write(v.data(), v.size() * sizeof(T));
  }

  /// What was written (empty when writing to a stream).
  const std::string& bytes() const noexcept { return bytes_; }
  std::string take() noexcept { return std::move(bytes_); }

 private:
  void write(const void* data, std::size_t size) {
    if (out_) out_->write(static_cast<const char*>(data), std::streamsize(size));
    else bytes_.append(static_cast<const char*>(data), size);
  }
  std::ostream* out_ = nullptr;
  std::string bytes_;
};

/// Reads what BinaryWriter wrote, from bytes (not copied: they must outlive the reader) or
/// from a std::istream (reading exactly what was written, so that more can follow).
class BinaryReader {
 public:
  /// The largest vector a stream may claim (a reader over bytes knows what is left).
  static constexpr std::uint64_t kMaxStreamedBytes = std::uint64_t{1} << 34;

  explicit BinaryReader(std::string_view bytes) noexcept : bytes_(bytes) {}
  explicit BinaryReader(std::istream& in) noexcept : in_(&in) {}

  template <class T>
  T get() {
    T value;
    get(value);
    return value;
  }
  template <class T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    read(&value, sizeof(T));
  }
  /// `size` raw bytes.
  std::string get_bytes(std::size_t size) {
    if (!in_ && size > bytes_.size() - pos_) throw std::runtime_error("checkpoint: truncated");
    std::string s(size, '\0');
    read(s.data(), size);
    return s;
  }
  std::string get_string() { return get_bytes(std::size_t(get<std::uint64_t>())); }
  template <class T>
  void get_vector(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > kMaxStreamedBytes / sizeof(T)) throw std::runtime_error("checkpoint: corrupt size");
    if (!in_ && n * sizeof(T) > bytes_.size() - pos_) throw std::runtime_error("checkpoint: truncated");
    v.resize(std::size_t(n));
    read(v.data(), std::size_t(n) * sizeof(T));
  }
  /// get_vector for an array whose size the reader's options fix: one of `sizes` (an
  /// accumulator not yet filled may be empty). One written with other options is refused,
  /// naming the array (`what`), rather than resized behind the reader's back.
  template <class T>
  void get_vector_sized(std::vector<T>& v, std::initializer_list<std::size_t> sizes, const char* what) {
    get_vector(v);
    for (const std::size_t s : sizes)
      if (v.size() == s) return;
    throw std::runtime_error(std::string("checkpoint: ") + what + " has " + std::to_string(v.size()) +
                             " entries, the scene's observer expects " + std::to_string(*sizes.begin()) +
                             " (written with other observer options)");
  }

  /// Every byte read (a reader over bytes only; over a stream, always false).
  bool done() const noexcept { return !in_ && pos_ == bytes_.size(); }

 private:
  void read(void* data, std::size_t size) {
    if (in_) {
      in_->read(static_cast<char*>(data), std::streamsize(size));
      if (!*in_) throw std::runtime_error("checkpoint: truncated");
      return;
    }
    if (size > bytes_.size() - pos_) throw std::runtime_error("checkpoint: truncated");
    if (size > 0) std::memcpy(data, bytes_.data() + pos_, size);
    pos_ += size;
  }
  std::istream* in_ = nullptr;
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace syncseg::edmd
