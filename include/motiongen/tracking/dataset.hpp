// Tracking datasets (thesis ch. 2.5): functional reference trajectories executed on a plant, with
// the reference (q_r, q̇_r, q̈_r) and the observation (q_o, q̇_o as the plant reports them, q̈_o
// from the not-a-knot cubic spline through q_o, as the thesis estimates the acceleration its
// robot cannot measure) at the same 20 Hz times; and the file format they are kept in.
//
// File format "MGTRACK" version 1, integers and doubles little-endian:
//   bytes 0-7   magic "MGTRACK" followed by a 0 byte
//   u32         format version (1)
//   u32         dof
//   f64         dt, s (the sampling period of every record)
//   u64 R       number of records; then per record:
//     u64 N       samples
//     f64 max_speed (rad/s the reference was timed to), f64 payload (kg), f64 extra_time (s)
//     6 x dof x N f64   q_r, qd_r, qdd_r, q_o, qd_o, qdd_o, each column-major (joint fastest)
//   u64         FNV-1a hash of every preceding byte
// load_dataset() validates the whole file (magic, version, sizes against the file length, finite
// values, checksum) and names the file and what is wrong.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "motiongen/core/binary_io.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/plant.hpp"
#include "motiongen/tracking/execution.hpp"
#include "motiongen/tracking/functional_trajectories.hpp"

namespace motiongen::tracking {

inline constexpr std::uint32_t kDatasetFormatVersion = 1;

struct TrackingRecord {
  double max_speed = 0.0, payload_kg = 0.0, extra_time_s = 0.0;
  Eigen::MatrixXd q_r, qd_r, qdd_r;  // reference, dof x N
  Eigen::MatrixXd q_o, qd_o, qdd_o;  // observation at the same times
  Index size() const { return q_r.cols(); }
};

struct TrackingDataset {
  Index dof = 0;
  double dt = 0.0;
  std::vector<TrackingRecord> records;
  /// Recorded time, s (samples x dt).
  double duration_s() const {
    double n = 0;
    for (const auto& r : records) n += static_cast<double>(r.size());
    return n * dt;
  }
};

/// Observed acceleration by the not-a-knot cubic spline through the observed positions.
inline Eigen::MatrixXd spline_acceleration(const Eigen::MatrixXd& q_o, double dt) {
  JointTrajectory t(Eigen::VectorXd::LinSpaced(q_o.cols(), 0.0, dt * static_cast<double>(q_o.cols() - 1)), q_o);
  t.spline_derivatives();
  return t.qdd();
}

/// Records functional trajectories on `plant` until `seconds` of reference time are collected,
/// the speeds taken in turn (the thesis: 0.6, 0.8 and 1.0 rad/s in equal parts). `valid` is the
/// generator's per-configuration check. `progress(done_s)` is called after each record.
template <Plant P, class Valid, class Progress>
TrackingDataset record_dataset(P& plant, FunctionalTrajectoryGenerator& generator, Rng& rng, double seconds,
                               const std::vector<double>& speeds, Valid&& valid, Progress&& progress,
                               double payload_kg = 0.0) {
  check(seconds > 0 && std::isfinite(seconds), "record_dataset: seconds = ", seconds, " must be positive");
  check(!speeds.empty(), "record_dataset: no speeds given");
  check(std::abs(generator.options().dt - plant.dt()) < 1e-12, "record_dataset: the generator samples every ",
        generator.options().dt, " s but the plant is commanded every ", plant.dt(), " s");
  TrackingDataset ds;
  ds.dof = static_cast<Index>(plant.dof());
  ds.dt = plant.dt();
  PlantObservation obs(ds.dof);
  Execution ex;
  Rng plant_rng = rng.split(1), traj_rng = rng.split(2);
  std::size_t k = 0;
  while (ds.duration_s() < seconds) {
    const double speed = speeds[k++ % speeds.size()];
    const auto tr = generator.sample(traj_rng, speed, valid);
    const auto& R = tr.reference;
    execute(plant, plant_rng, R.q(), R.q(), R.qd(), {}, ex, obs);
    TrackingRecord rec;
    rec.max_speed = speed;
    rec.payload_kg = payload_kg;
    rec.extra_time_s = ex.extra_time_s;
    rec.q_r = R.q();
    rec.qd_r = R.qd();
    rec.qdd_r = R.qdd();
    rec.q_o = ex.q;
    rec.qd_o = ex.qd;
    rec.qdd_o = spline_acceleration(ex.q, ds.dt);
    ds.records.push_back(std::move(rec));
    progress(ds.duration_s());
  }
  return ds;
}

namespace detail {
inline constexpr char kDatasetMagic[8] = {'M', 'G', 'T', 'R', 'A', 'C', 'K', '\0'};
}

inline std::vector<unsigned char> encode_dataset(const TrackingDataset& ds) {
  using namespace binary;
  std::vector<unsigned char> out(detail::kDatasetMagic, detail::kDatasetMagic + 8);
  put_uint<std::uint32_t>(out, kDatasetFormatVersion);
  put_uint<std::uint32_t>(out, static_cast<std::uint32_t>(ds.dof));
  put_float<double>(out, ds.dt);
  put_uint<std::uint64_t>(out, ds.records.size());
  for (const auto& r : ds.records) {
    put_uint<std::uint64_t>(out, static_cast<std::uint64_t>(r.size()));
    put_float<double>(out, r.max_speed);
    put_float<double>(out, r.payload_kg);
    put_float<double>(out, r.extra_time_s);
    for (const Eigen::MatrixXd* m : {&r.q_r, &r.qd_r, &r.qdd_r, &r.q_o, &r.qd_o, &r.qdd_o}) {
      check(m->rows() == ds.dof && m->cols() == r.size(), "save_dataset: a record's matrices must all be ", ds.dof,
            " x ", r.size());
      for (Index i = 0; i < m->size(); ++i) put_float<double>(out, m->data()[i]);
    }
  }
  put_uint<std::uint64_t>(out, fnv1a(out.data(), out.size()));
  return out;
}

inline void save_dataset(const std::filesystem::path& path, const TrackingDataset& ds) {
  const auto bytes = encode_dataset(ds);
  std::ofstream f(path, std::ios::binary);
  check(static_cast<bool>(f), "save_dataset: cannot open '", path.string(), "' for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  check(static_cast<bool>(f), "save_dataset: writing '", path.string(), "' failed");
}

inline TrackingDataset decode_dataset(const std::vector<unsigned char>& b, const std::string& name) {
  using namespace binary;
  auto need = [&](std::size_t at, std::size_t n, const char* what) {
    check(at + n <= b.size(), "load_dataset: '", name, "' is truncated (", b.size(), " bytes; ", what, " needs bytes ",
          at, "-", at + n, ")");
  };
  need(0, 8, "the magic");
  check(std::equal(b.begin(), b.begin() + 8, detail::kDatasetMagic), "load_dataset: '", name,
        "' is not a motiongen tracking dataset (bad magic)");
  need(8, 4 + 4 + 8 + 8, "the header");
  const auto version = get_uint<std::uint32_t>(&b[8]);
  check(version == kDatasetFormatVersion, "load_dataset: '", name, "' has format version ", version, "; this build reads ",
        kDatasetFormatVersion);
  check(b.size() >= 8 && get_uint<std::uint64_t>(&b[b.size() - 8]) == fnv1a(b.data(), b.size() - 8),
        "load_dataset: '", name, "' is corrupt or truncated (checksum mismatch)");
  TrackingDataset ds;
  ds.dof = static_cast<Index>(get_uint<std::uint32_t>(&b[12]));
  ds.dt = get_float<double>(&b[16]);
  check(ds.dof >= 1 && std::isfinite(ds.dt) && ds.dt > 0, "load_dataset: '", name, "' has dof ", ds.dof, " and dt ", ds.dt);
  const auto records = get_uint<std::uint64_t>(&b[24]);
  std::size_t at = 32;
  const std::size_t body = b.size() - 8;
  for (std::uint64_t k = 0; k < records; ++k) {
    check(at + 32 <= body, "load_dataset: '", name, "' is truncated in record ", k);
    const auto n = get_uint<std::uint64_t>(&b[at]);
    TrackingRecord r;
    r.max_speed = get_float<double>(&b[at + 8]);
    r.payload_kg = get_float<double>(&b[at + 16]);
    r.extra_time_s = get_float<double>(&b[at + 24]);
    at += 32;
    const std::size_t values = static_cast<std::size_t>(ds.dof) * n;
    check(n >= 1 && values / n == static_cast<std::size_t>(ds.dof) && at + 6 * 8 * values <= body, "load_dataset: '",
          name, "' record ", k, " claims ", n, " samples, more than the file holds");
    for (Eigen::MatrixXd* m : {&r.q_r, &r.qd_r, &r.qdd_r, &r.q_o, &r.qd_o, &r.qdd_o}) {
      m->resize(ds.dof, static_cast<Index>(n));
      for (std::size_t i = 0; i < values; ++i, at += 8) m->data()[i] = get_float<double>(&b[at]);
      check(m->allFinite(), "load_dataset: '", name, "' record ", k, " has a non-finite value");
    }
    ds.records.push_back(std::move(r));
  }
  check(at == body, "load_dataset: '", name, "' has ", body - at, " bytes after its last record");
  return ds;
}

inline TrackingDataset load_dataset(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  check(static_cast<bool>(f), "load_dataset: cannot open '", path.string(), "'");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return decode_dataset(bytes, path.string());
}

}  // namespace motiongen::tracking
