#pragma once
// Raw binary (de)serialisation of trivially copyable values and vectors, for checkpoints.
#include <cstdint>
#include <initializer_list>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace syncseg::edmd {

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void get(std::istream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw std::runtime_error("checkpoint: truncated");
}
template <class T>
void put_vec(std::ostream& out, const std::vector<T>& v) {
  put(out, std::uint64_t(v.size()));
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}
template <class T>
void get_vec(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > (std::uint64_t{1} << 34) / sizeof(T)) throw std::runtime_error("checkpoint: corrupt size");
  v.resize(std::size_t(n));
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
  if (!in) throw std::runtime_error("checkpoint: truncated");
}

/// get_vec for an array whose size the observer's options fix: one of `sizes` (an
/// accumulator not yet filled may be empty). A checkpoint written with other options is
/// refused, naming the array, rather than resized behind the observer's back.
template <class T>
void get_vec_sized(std::istream& in, std::vector<T>& v, std::initializer_list<std::size_t> sizes, const char* what) {
  get_vec(in, v);
  for (const std::size_t s : sizes)
    if (v.size() == s) return;
  throw std::runtime_error(std::string("checkpoint: ") + what + " has " + std::to_string(v.size()) +
                           " entries, the scene's observer expects " + std::to_string(*sizes.begin()) +
                           " (written with other observer options)");
}

}  // namespace syncseg::edmd
