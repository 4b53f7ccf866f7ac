// GaussianPolicy: the actor of thesis ch. 5.3 together with what it needs to act on raw
// observations, so a saved policy acts exactly as it did in training.
//
//   observation ──RunningMeanStd (frozen copy, clamp ±5)──► mean network (ELU MLP) ──► μ
//                                                           free log-std vector   ──► ℓ
//   action in [−1, 1]: clamp(μ) (deterministic) or clamp(μ + e^ℓ ε), ε ~ N(0, I); then mapped
//   affinely onto the task's bounds (rl/environment.hpp).
// The clamp is the method's projection (rl_games' clip_actions), not input validation.
//
// File format "MGRLPOL" version 1 (little-endian): magic (8 bytes), u32 version, u32 scalar size,
// u64 L + L bytes of the actor's describe(), u64 n + n doubles of observation mean, n of
// variance, then count, eps, clip (doubles); u64 m + m doubles of action low, m of action high;
// u64 N + N scalars of actor parameters; u64 FNV-1a of all preceding bytes. load_policy checks
// everything before it changes the policy, and names the file and the field that is wrong.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "motiongen/core/binary_io.hpp"
#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/free_vector.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/rl/environment.hpp"
#include "motiongen/rl/running_stats.hpp"

namespace motiongen::rl {

/// Three hidden ELU layers: the thesis's 57 → 512 → 256 → 128 → 11 shape (sizes are runtime).
template <class S>
using EluMlp = nn::Sequential<nn::Linear<S>, nn::Elu<S>, nn::Linear<S>, nn::Elu<S>, nn::Linear<S>, nn::Elu<S>, nn::Linear<S>>;
/// Outputs [μ; ℓ]: the mean network beside a state-independent log-std.
template <class S>
using GaussianActor = nn::Concat<EluMlp<S>, nn::FreeVector<S>>;

struct HiddenSizes {
  Index h1 = 512, h2 = 256, h3 = 128;  // thesis ch. 5.3
};

template <class S>
EluMlp<S> make_elu_mlp(Index in, HiddenSizes h, Index out) {
  using nn::Elu;
  using nn::Linear;
  return EluMlp<S>(Linear<S>(in, h.h1), Elu<S>(h.h1), Linear<S>(h.h1, h.h2), Elu<S>(h.h2), Linear<S>(h.h2, h.h3),
                   Elu<S>(h.h3), Linear<S>(h.h3, out));
}

template <class S>
GaussianActor<S> make_gaussian_actor(Index obs, HiddenSizes h, Index act, double init_log_std) {
  return GaussianActor<S>(make_elu_mlp<S>(obs, h, act), nn::FreeVector<S>(obs, act, static_cast<S>(init_log_std)));
}

template <class S = float>
class GaussianPolicy {
 public:
  using Actor = GaussianActor<S>;

  GaussianPolicy(Index obs_size, Index act_size, HiddenSizes hidden, double init_log_std, Eigen::VectorXd action_low,
                 Eigen::VectorXd action_high)
      : actor_(make_gaussian_actor<S>(obs_size, hidden, act_size, init_log_std)),
        obs_stats_(obs_size),
        low_(std::move(action_low)),
        high_(std::move(action_high)) {
    check(low_.size() == act_size && high_.size() == act_size, "GaussianPolicy: action bounds have sizes ", low_.size(),
          " and ", high_.size(), ", expected ", act_size);
    check((low_.array() < high_.array()).all() && low_.allFinite() && high_.allFinite(),
          "GaussianPolicy: action bounds must be finite with low < high");
  }

  [[nodiscard]] Index observation_size() const { return actor_.input_size(); }
  [[nodiscard]] Index action_size() const { return low_.size(); }
  [[nodiscard]] nn::Network<Actor>& actor() { return actor_; }
  [[nodiscard]] const nn::Network<Actor>& actor() const { return actor_; }
  [[nodiscard]] RunningMeanStd& observation_stats() { return obs_stats_; }
  [[nodiscard]] const RunningMeanStd& observation_stats() const { return obs_stats_; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }
  /// The current log-std vector ℓ (the actor's last action_size() parameters).
  [[nodiscard]] auto log_std() const { return actor_.params().tail(action_size()); }

  /// Actions in the task's units for raw observations (columns). Deterministic: the mean;
  /// otherwise one normal draw per entry from rng, column by column. Allocates only when the
  /// batch is larger than any before.
  void act(const Eigen::Ref<const Eigen::MatrixXd>& obs, Eigen::Ref<Eigen::MatrixXd> actions, bool deterministic,
           Rng* rng = nullptr) {
    check(obs.rows() == observation_size(), "GaussianPolicy::act: observations have ", obs.rows(), " rows, expected ",
          observation_size());
    check(actions.rows() == action_size() && actions.cols() == obs.cols(), "GaussianPolicy::act: actions are ",
          actions.rows(), "x", actions.cols(), ", expected ", action_size(), "x", obs.cols());
    check(deterministic || rng != nullptr, "GaussianPolicy::act: a stochastic action needs an Rng");
    check(obs.allFinite(), "GaussianPolicy::act: an observation is not finite");
    const Index B = obs.cols();
    prepare(B);
    auto x = x_.leftCols(B);
    auto y = y_.leftCols(B);
    obs_stats_.normalize(obs, x);
    actor_.forward(x, y, *ws_);
    const Index A = action_size();
    for (Index j = 0; j < B; ++j)
      for (Index i = 0; i < A; ++i) {
        double a = static_cast<double>(y(i, j));
        if (!deterministic) a += std::exp(static_cast<double>(y(A + i, j))) * rng->normal();
        const double unit = std::clamp(a, -1.0, 1.0);
        actions(i, j) = low_[i] + (unit + 1.0) * 0.5 * (high_[i] - low_[i]);
      }
  }

  /// Makes act() allocation-free for batches of up to `cols` observations.
  void prepare(Index cols) {
    if (cols <= capacity_) {
      if (cols != ws_cols_) {
        actor_.reshape(*ws_, nn::Shape{1, cols});
        ws_cols_ = cols;
      }
      return;
    }
    x_.resize(observation_size(), cols);
    y_.resize(2 * action_size(), cols);
    ws_ = std::make_unique<typename Actor::Workspace>(actor_.make_workspace(nn::Shape{1, cols}));
    capacity_ = ws_cols_ = cols;
  }

 private:
  nn::Network<Actor> actor_;
  RunningMeanStd obs_stats_;
  Eigen::VectorXd low_, high_;
  MatrixX<S> x_, y_;
  std::unique_ptr<typename Actor::Workspace> ws_;
  Index capacity_ = 0, ws_cols_ = 0;
};

namespace detail {
inline constexpr char kPolicyMagic[8] = {'M', 'G', 'R', 'L', 'P', 'O', 'L', '\0'};
inline constexpr std::uint32_t kPolicyFormatVersion = 1;

inline void put_vector(std::vector<unsigned char>& out, const Eigen::VectorXd& v) {
  binary::put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(v.size()));
  for (Index i = 0; i < v.size(); ++i) binary::put_float<double>(out, v[i]);
}
inline Eigen::VectorXd get_vector(binary::Reader& r, Index expected, const std::string& source, const char* what) {
  const auto n = r.count(8, what);
  check(static_cast<Index>(n) == expected, source, ": ", what, " has ", n, " entries, the policy has ", expected);
  Eigen::VectorXd v(static_cast<Index>(n));
  for (Index i = 0; i < v.size(); ++i) v[i] = r.real<double>(what);
  check(v.allFinite(), source, ": ", what, " holds a non-finite value");
  return v;
}
}  // namespace detail

template <class S>
void save_policy(const std::string& path, const GaussianPolicy<S>& policy) {
  std::vector<unsigned char> out(detail::kPolicyMagic, detail::kPolicyMagic + 8);
  binary::put_uint<std::uint32_t>(out, detail::kPolicyFormatVersion);
  binary::put_uint<std::uint32_t>(out, sizeof(S));
  const std::string desc = policy.actor().describe();
  binary::put_uint<std::uint64_t>(out, desc.size());
  out.insert(out.end(), desc.begin(), desc.end());
  const RunningMeanStd& st = policy.observation_stats();
  detail::put_vector(out, st.mean());
  detail::put_vector(out, st.var());
  binary::put_float<double>(out, st.count());
  binary::put_float<double>(out, st.options().eps);
  binary::put_float<double>(out, st.options().clip);
  detail::put_vector(out, policy.action_low());
  detail::put_vector(out, policy.action_high());
  const auto& p = policy.actor().params();
  binary::put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(p.size()));
  for (Index k = 0; k < p.size(); ++k) binary::put_float<S>(out, p[k]);
  binary::put_uint<std::uint64_t>(out, binary::fnv1a(out.data(), out.size()));
  const std::string part = path + ".part";
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    check(f.good(), part, ": cannot open for writing");
    f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
    check(f.good(), part, ": write failed");
  }
  check(std::rename(part.c_str(), path.c_str()) == 0, path, ": cannot rename ", part, " to it");
}

/// Loads a policy saved for the same actor shape and scalar type; `policy` is unchanged on error.
template <class S>
void load_policy(const std::string& path, GaussianPolicy<S>& policy) {
  std::ifstream f(path, std::ios::binary);
  check(f.good(), path, ": cannot open for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  check(bytes.size() >= 16 && std::memcmp(bytes.data(), detail::kPolicyMagic, 8) == 0, path,
        ": not a motiongen policy file (magic 'MGRLPOL' missing)");
  check(bytes.size() >= 24, path, ": truncated header (", bytes.size(), " bytes)");
  const std::size_t end = bytes.size() - 8;
  check(binary::get_uint<std::uint64_t>(bytes.data() + end) == binary::fnv1a(bytes.data(), end), path,
        ": checksum mismatch (file truncated or corrupted)");
  binary::Reader r(bytes, path, end);
  r.seek(8);
  const auto version = r.uint<std::uint32_t>("version");
  check(version == detail::kPolicyFormatVersion, path, ": format version ", version, ", this build reads version ",
        detail::kPolicyFormatVersion);
  const auto scalar = r.uint<std::uint32_t>("scalar size");
  check(scalar == sizeof(S), path, ": stored with ", scalar, "-byte scalars, the policy uses ", sizeof(S));
  const auto dlen = r.count(1, "description");
  const std::string desc = r.text(static_cast<std::size_t>(dlen), "description");
  check(desc == policy.actor().describe(), path, ": actor mismatch: file holds '", desc, "', policy is '",
        policy.actor().describe(), "'");
  const Index n = policy.observation_size(), m = policy.action_size();
  Eigen::VectorXd mean = detail::get_vector(r, n, path, "observation mean");
  Eigen::VectorXd var = detail::get_vector(r, n, path, "observation variance");
  const double count = r.real<double>("observation count"), eps = r.real<double>("eps"), clip = r.real<double>("clip");
  check(eps == policy.observation_stats().options().eps && clip == policy.observation_stats().options().clip, path,
        ": normalizer options eps ", eps, ", clip ", clip, " differ from the policy's ");
  Eigen::VectorXd low = detail::get_vector(r, m, path, "action low");
  Eigen::VectorXd high = detail::get_vector(r, m, path, "action high");
  check(low == policy.action_low() && high == policy.action_high(), path,
        ": action bounds differ from the policy's (another task?)");
  const auto count_params = r.count(sizeof(S), "parameters");
  check(static_cast<Index>(count_params) == policy.actor().param_size(), path, ": holds ", count_params,
        " parameters, the actor has ", policy.actor().param_size());
  VectorX<S> params(static_cast<Index>(count_params));
  for (Index k = 0; k < params.size(); ++k) params[k] = r.real<S>("parameters");
  check(params.allFinite(), path, ": a parameter is not finite");
  check(r.position() == end, path, ": ", end - r.position(), " trailing bytes before the checksum");
  policy.observation_stats().set(mean, var, count);
  policy.actor().params() = params;
}

}  // namespace motiongen::rl
