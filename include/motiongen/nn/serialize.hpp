// Save and load of a network's parameters in a documented, versioned binary format.
//
// Format "MGNN" version 1, all integers and scalars little-endian:
//   bytes 0-7    magic "MGNNPAR" followed by a 0 byte
//   u32          format version (1)
//   u32          scalar size in bytes (4 = float, 8 = double) of the stored values
//   u64 L, L bytes   the model's describe() string: layer types and shapes, e.g.
//                    "Sequential(Linear(42,64),ReLU(64),...)" — the shape check on load
//   u64 N        parameter count
//   N scalars    the flat parameter vector (standardization statistics included)
//   u64          FNV-1a 64-bit hash of every preceding byte (detects truncation and corruption)
// load() reads and validates the whole file before touching the parameters: a truncated,
// foreign, corrupt or mismatched file throws Error naming the file and what is wrong, and the
// model is unchanged. A float file loads into a double model and vice versa (values converted).
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "motiongen/core/binary_io.hpp"
#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

inline constexpr std::uint32_t kParamsFormatVersion = 1;

namespace detail {

inline constexpr char kParamsMagic[8] = {'M', 'G', 'N', 'N', 'P', 'A', 'R', '\0'};

using binary::fnv1a;
using binary::get_float;
using binary::get_uint;
using binary::put_float;
using binary::put_uint;

}  // namespace detail

/// Encodes `params` of a model described by `description` (Layer::describe()).
template <class S>
std::vector<unsigned char> encode_params(const std::string& description, const VectorX<S>& params) {
  static_assert(sizeof(S) == 4 || sizeof(S) == 8, "encode_params: float or double only");
  std::vector<unsigned char> out(detail::kParamsMagic, detail::kParamsMagic + 8);
  detail::put_uint<std::uint32_t>(out, kParamsFormatVersion);
  detail::put_uint<std::uint32_t>(out, sizeof(S));
  detail::put_uint<std::uint64_t>(out, description.size());
  out.insert(out.end(), description.begin(), description.end());
  detail::put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(params.size()));
  for (Index k = 0; k < params.size(); ++k) detail::put_float<S>(out, params(k));
  detail::put_uint<std::uint64_t>(out, detail::fnv1a(out.data(), out.size()));
  return out;
}

/// Decodes bytes written by encode_params into `params` (resized to the model's count) after
/// checking everything; `source` names the file in messages. `params` is untouched on error.
template <class S>
void decode_params(const std::vector<unsigned char>& in, const std::string& description, Index expected_count,
                   VectorX<S>& params, const std::string& source) {
  const std::size_t n = in.size();
  check(n >= 8 && std::memcmp(in.data(), detail::kParamsMagic, 8) == 0, source,
        ": not a motiongen parameter file (magic 'MGNNPAR' missing)");
  check(n >= 24, source, ": truncated header (", n, " bytes)");
  const auto version = detail::get_uint<std::uint32_t>(in.data() + 8);
  check(version == kParamsFormatVersion, source, ": format version ", version, ", this build reads version ",
        kParamsFormatVersion);
  const auto scalar = detail::get_uint<std::uint32_t>(in.data() + 12);
  check(scalar == 4 || scalar == 8, source, ": scalar size ", scalar, " bytes is neither float nor double");
  const auto dlen = detail::get_uint<std::uint64_t>(in.data() + 16);
  check(dlen <= n - 24, source, ": truncated (description of ", dlen, " bytes does not fit)");
  const std::string desc(reinterpret_cast<const char*>(in.data() + 24), static_cast<std::size_t>(dlen));
  const std::size_t at = 24 + static_cast<std::size_t>(dlen);
  check(n >= at + 8, source, ": truncated before the parameter count");
  const auto count = detail::get_uint<std::uint64_t>(in.data() + at);
  check(count <= (n - at - 8) / scalar, source, ": truncated (", count, " parameters announced, file has ", n, " bytes)");
  const std::size_t end = at + 8 + static_cast<std::size_t>(count) * scalar;
  check(n == end + 8, source, ": ", n < end + 8 ? "truncated" : "trailing bytes", " (", n, " bytes, expected ", end + 8, ")");
  check(detail::get_uint<std::uint64_t>(in.data() + end) == detail::fnv1a(in.data(), end), source,
        ": checksum mismatch (file corrupted)");
  check(desc == description, source, ": model mismatch: file holds '", desc, "', model is '", description, "'");
  check(static_cast<Index>(count) == expected_count, source, ": holds ", count, " parameters, model has ", expected_count);
  VectorX<S> values(static_cast<Index>(count));
  for (std::size_t k = 0; k < count; ++k) {
    const unsigned char* p = in.data() + at + 8 + k * scalar;
    values(static_cast<Index>(k)) = scalar == 8 ? static_cast<S>(detail::get_float<double>(p)) : static_cast<S>(detail::get_float<float>(p));
  }
  check_finite(values, source + ": parameters");
  params = std::move(values);
}

/// Writes the model's parameters to `path`.
template <class L>
void save_params(const std::string& path, const L& layer, const VectorX<typename L::Scalar>& params) {
  check_size(params.size(), layer.param_size(), "save_params parameters");
  const auto bytes = encode_params(layer.describe(), params);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  check(f.good(), path, ": cannot open for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  check(f.good(), path, ": write failed");
}

/// Reads parameters saved for the same model (same describe()) into `params`.
template <class L>
void load_params(const std::string& path, const L& layer, VectorX<typename L::Scalar>& params) {
  std::ifstream f(path, std::ios::binary);
  check(f.good(), path, ": cannot open for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  decode_params(bytes, layer.describe(), layer.param_size(), params, path);
}

}  // namespace motiongen::nn
