// Little-endian byte encoding and the FNV-1a checksum shared by motiongen's binary files (the
// network parameter files of nn/serialize.hpp, the tracking datasets of tracking/dataset.hpp):
// byte order is written explicitly so that files are portable across hosts.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "motiongen/core/error.hpp"

namespace motiongen::binary {

/// FNV-1a 64-bit hash of n bytes.
inline std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ull;
  }
  return h;
}

template <class U>
void put_uint(std::vector<unsigned char>& out, U v) {
  for (std::size_t k = 0; k < sizeof(U); ++k) out.push_back(static_cast<unsigned char>((v >> (8 * k)) & 0xFF));
}

template <class U>
U get_uint(const unsigned char* p) {
  U v = 0;
  for (std::size_t k = 0; k < sizeof(U); ++k) v |= static_cast<U>(p[k]) << (8 * k);
  return v;
}

template <class F>
void put_float(std::vector<unsigned char>& out, F v) {
  using U = std::conditional_t<sizeof(F) == 8, std::uint64_t, std::uint32_t>;
  U u;
  std::memcpy(&u, &v, sizeof u);
  put_uint(out, u);
}

template <class F>
F get_float(const unsigned char* p) {
  using U = std::conditional_t<sizeof(F) == 8, std::uint64_t, std::uint32_t>;
  const U u = get_uint<U>(p);
  F v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

/// Sequential little-endian reader over a byte buffer that names `source` and the field in the
/// error when the buffer ends early.
class Reader {
 public:
  Reader(const std::vector<unsigned char>& bytes, std::string source, std::size_t end)
      : b_(bytes), source_(std::move(source)), end_(end) {}
  template <class U>
  U uint(const char* what) {
    need(sizeof(U), what);
    const U v = get_uint<U>(b_.data() + at_);
    at_ += sizeof(U);
    return v;
  }
  template <class F>
  F real(const char* what) {
    need(sizeof(F), what);
    const F v = get_float<F>(b_.data() + at_);
    at_ += sizeof(F);
    return v;
  }
  /// A count of items of `item_bytes` each that must fit in what is left.
  std::uint64_t count(std::size_t item_bytes, const char* what) {
    const auto n = uint<std::uint64_t>(what);
    check(item_bytes == 0 || n <= (end_ - at_) / item_bytes, source_, ": truncated (", what, " announces ", n,
          " items, ", end_ - at_, " bytes are left)");
    return n;
  }
  std::string text(std::size_t n, const char* what) {
    need(n, what);
    std::string s(reinterpret_cast<const char*>(b_.data() + at_), n);
    at_ += n;
    return s;
  }
  [[nodiscard]] std::size_t position() const { return at_; }
  void seek(std::size_t at) { at_ = at; }

 private:
  void need(std::size_t n, const char* what) const {
    check(at_ + n <= end_, source_, ": truncated (", what, " needs bytes ", at_, "-", at_ + n, ", the data ends at ",
          end_, ")");
  }
  const std::vector<unsigned char>& b_;
  std::string source_;
  std::size_t end_;
  std::size_t at_ = 0;
};

}  // namespace motiongen::binary
