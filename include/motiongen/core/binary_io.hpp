// Little-endian byte encoding and the FNV-1a checksum shared by motiongen's binary files (the
// network parameter files of nn/serialize.hpp, the tracking datasets of tracking/dataset.hpp):
// byte order is written explicitly so that files are portable across hosts.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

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

}  // namespace motiongen::binary
