// Training checkpoints: everything a training loop needs to continue exactly where it stopped,
// so that an interrupted and resumed run gives bit-identical parameters to an uninterrupted one.
//
// Format "MGNNCKP" version 1, little-endian (the conventions of the MGNN parameter files):
//   bytes 0-7    magic "MGNNCKP" followed by a 0 byte
//   u32          format version (1)
//   u32          scalar size in bytes (4 = float, 8 = double) of every stored vector
//   u64 L, L bytes   the model's describe() string
//   u64 N, N scalars the parameters
//   Adam         f64 beta1, beta2, eps, weight decay; u32 decoupled; u64 steps; N scalars m; N scalars v
//   Rng          4 x u64 xoshiro state, u64 key, f64 cached normal, u32 has cached normal
//   u64 epoch, u64 step   the loop's position (the step drives learning-rate schedules)
//   EarlyStopping f64 best loss, u64 epoch, u64 best epoch
//   u64 K, K x u64   the mini-batch order (MiniBatches::order: each epoch shuffles the last)
//   u64 M, M scalars the early-stopping snapshot of the parameters (M = 0 or N)
//   u64          FNV-1a 64-bit hash of every preceding byte
// Unlike a parameter file, a checkpoint is refused in the other scalar type: resuming in float
// what ran in double would not continue the same run. A truncated, corrupt, foreign or
// mismatched file is an Error naming the file and what does not match.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "motiongen/core/binary_io.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/nn/layer.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/training.hpp"

namespace motiongen::nn {

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

template <class S>
struct Checkpoint {
  VectorX<S> params;
  typename Adam<S>::State adam;
  Rng::State rng;                      // the loop's engine (shuffles and any other draws)
  std::uint64_t epoch = 0, step = 0;   // completed epochs and optimizer steps
  EarlyStopping::State stopping;
  std::vector<Index> batch_order;      // MiniBatches::order() at the checkpoint
  VectorX<S> best_params;              // empty when the loop keeps no snapshot
};

namespace detail {
inline constexpr char kCheckpointMagic[8] = {'M', 'G', 'N', 'N', 'C', 'K', 'P', '\0'};
}  // namespace detail

template <class S>
std::vector<unsigned char> encode_checkpoint(const std::string& description, const Checkpoint<S>& c) {
  static_assert(sizeof(S) == 4 || sizeof(S) == 8, "encode_checkpoint: float or double only");
  using namespace binary;
  const Index n = c.params.size();
  check(c.adam.m.size() == n && c.adam.v.size() == n, "encode_checkpoint: Adam moments of size ", c.adam.m.size(), "/",
        c.adam.v.size(), " for ", n, " parameters");
  check(c.best_params.size() == 0 || c.best_params.size() == n, "encode_checkpoint: snapshot of ",
        c.best_params.size(), " parameters for a model of ", n);
  std::vector<unsigned char> out(detail::kCheckpointMagic, detail::kCheckpointMagic + 8);
  put_uint<std::uint32_t>(out, kCheckpointFormatVersion);
  put_uint<std::uint32_t>(out, sizeof(S));
  put_uint<std::uint64_t>(out, description.size());
  out.insert(out.end(), description.begin(), description.end());
  auto put_vector = [&](const VectorX<S>& v) {
    for (Index k = 0; k < v.size(); ++k) put_float<S>(out, v(k));
  };
  put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(n));
  put_vector(c.params);
  const auto& o = c.adam.options;
  for (double x : {o.beta1, o.beta2, o.eps, o.weight_decay}) put_float<double>(out, x);
  put_uint<std::uint32_t>(out, o.decoupled ? 1u : 0u);
  put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(c.adam.steps));
  put_vector(c.adam.m);
  put_vector(c.adam.v);
  for (int k = 0; k < 4; ++k) put_uint<std::uint64_t>(out, c.rng.s[k]);
  put_uint<std::uint64_t>(out, c.rng.key);
  put_float<double>(out, c.rng.cached_normal);
  put_uint<std::uint32_t>(out, c.rng.has_cached_normal ? 1u : 0u);
  put_uint<std::uint64_t>(out, c.epoch);
  put_uint<std::uint64_t>(out, c.step);
  put_float<double>(out, c.stopping.best);
  put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(c.stopping.epoch));
  put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(c.stopping.best_epoch));
  put_uint<std::uint64_t>(out, c.batch_order.size());
  for (Index i : c.batch_order) put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(i));
  put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(c.best_params.size()));
  put_vector(c.best_params);
  put_uint<std::uint64_t>(out, fnv1a(out.data(), out.size()));
  return out;
}

/// Decodes and validates a checkpoint for the model `description` with `expected_count` parameters.
template <class S>
Checkpoint<S> decode_checkpoint(const std::vector<unsigned char>& in, const std::string& description,
                                Index expected_count, const std::string& source) {
  using namespace binary;
  const std::size_t size = in.size();
  check(size >= 8 && std::memcmp(in.data(), detail::kCheckpointMagic, 8) == 0, source,
        ": not a motiongen training checkpoint (magic 'MGNNCKP' missing)");
  check(size >= 24, source, ": truncated header (", size, " bytes)");
  Reader r(in, source, size - 8);
  r.seek(8);
  const auto version = r.uint<std::uint32_t>("the version");
  check(version == kCheckpointFormatVersion, source, ": checkpoint format version ", version, ", this build reads ",
        kCheckpointFormatVersion);
  check(get_uint<std::uint64_t>(in.data() + size - 8) == fnv1a(in.data(), size - 8), source,
        ": checksum mismatch (file truncated or corrupted)");
  const auto scalar = r.uint<std::uint32_t>("the scalar size");
  check(scalar == sizeof(S), source, ": holds ", scalar == 8 ? "double" : scalar == 4 ? "float" : "unknown", " values (",
        scalar, " bytes), this run is ", sizeof(S) == 8 ? "double" : "float",
        " (a checkpoint resumes the same run; load_params converts parameters)");
  const std::string desc = r.text(r.count(1, "the description"), "the description");
  check(desc == description, source, ": model mismatch: checkpoint holds '", desc, "', model is '", description, "'");
  const auto n = static_cast<Index>(r.count(sizeof(S), "the parameter count"));
  check(n == expected_count, source, ": holds ", n, " parameters, the model has ", expected_count);
  auto get_vector = [&](Index count, const char* what) {
    VectorX<S> v(count);
    for (Index k = 0; k < count; ++k) v(k) = r.real<S>(what);
    check_finite(v, source + ": " + what);
    return v;
  };
  Checkpoint<S> c;
  c.params = get_vector(n, "parameters");
  auto& o = c.adam.options;
  o.beta1 = r.real<double>("Adam beta1");
  o.beta2 = r.real<double>("Adam beta2");
  o.eps = r.real<double>("Adam eps");
  o.weight_decay = r.real<double>("Adam weight decay");
  o.decoupled = r.uint<std::uint32_t>("Adam decoupled flag") != 0;
  c.adam.steps = static_cast<long>(r.uint<std::uint64_t>("Adam steps"));
  c.adam.m = get_vector(n, "Adam first moment");
  c.adam.v = get_vector(n, "Adam second moment");
  for (int k = 0; k < 4; ++k) c.rng.s[k] = r.uint<std::uint64_t>("the Rng state");
  c.rng.key = r.uint<std::uint64_t>("the Rng key");
  c.rng.cached_normal = r.real<double>("the Rng cached normal");
  c.rng.has_cached_normal = r.uint<std::uint32_t>("the Rng flag") != 0;
  c.epoch = r.uint<std::uint64_t>("the epoch");
  c.step = r.uint<std::uint64_t>("the step");
  c.stopping.best = r.real<double>("the best validation loss");
  c.stopping.epoch = static_cast<int>(r.uint<std::uint64_t>("the early-stopping epoch"));
  c.stopping.best_epoch = static_cast<int>(r.uint<std::uint64_t>("the best epoch"));
  const auto k = r.count(8, "the mini-batch order");
  c.batch_order.resize(static_cast<std::size_t>(k));
  for (auto& i : c.batch_order) i = static_cast<Index>(r.uint<std::uint64_t>("the mini-batch order"));
  const auto m = static_cast<Index>(r.count(sizeof(S), "the snapshot"));
  check(m == 0 || m == n, source, ": snapshot of ", m, " parameters for a model of ", n);
  c.best_params = get_vector(m, "the snapshot");
  check(r.position() == size - 8, source, ": ", size - 8 - r.position(), " unexpected bytes before the checksum");
  return c;
}

template <class L>
void save_checkpoint(const std::string& path, const L& layer, const Checkpoint<typename L::Scalar>& c) {
  check_size(c.params.size(), layer.param_size(), "save_checkpoint parameters");
  const auto bytes = encode_checkpoint(layer.describe(), c);
  // Written beside the target and renamed, so an interruption never leaves half a checkpoint.
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    check(f.good(), tmp, ": cannot open for writing");
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    check(f.good(), tmp, ": write failed");
  }
  check(std::rename(tmp.c_str(), path.c_str()) == 0, path, ": cannot replace with ", tmp);
}

template <class L>
Checkpoint<typename L::Scalar> load_checkpoint(const std::string& path, const L& layer) {
  std::ifstream f(path, std::ios::binary);
  check(f.good(), path, ": cannot open for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return decode_checkpoint<typename L::Scalar>(bytes, layer.describe(), layer.param_size(), path);
}

}  // namespace motiongen::nn
