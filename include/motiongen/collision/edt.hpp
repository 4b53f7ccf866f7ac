// Exact Euclidean distance transforms in linear time: Felzenszwalb & Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8(19), 2012.
//
// The 1-D transform D(q) = min_p (q - p)^2 + f(p) is the lower envelope of parabolas rooted at
// (p, f(p)): one scan builds the envelope (vertices v, boundaries z), a second reads it off; both
// O(n). The squared Euclidean distance is separable, so the 3-D transform applies the 1-D one
// along x, then y, then z: O(N) for N voxels, scratch O(max side).
//
// The signed transform (two unsigned ones: sites = occupied for free voxels, sites = free for
// occupied ones) puts the zero level on voxel FACES (collision-notes.md, sec. 1.3 and 2.2):
//   free voxel:      +(sqrt(D_out) - 1/2)   (the first free voxel next to an obstacle reads +1/2)
//   occupied voxel:  -(sqrt(D_in)  - 1/2)
// in voxel units. Raw centre-to-centre values (+1 next to an obstacle) overstate clearance by
// half a voxel on average and by up to ~1.3 voxels with interpolation. With no site at all
// (an empty or a full grid) the distance is capped at the grid diagonal, so values stay finite.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

/// Voxel counts along x, y, z; linear index x + nx * (y + ny * z) (x fastest).
using GridDims = Eigen::Array<Index, 3, 1>;

namespace detail {

/// 1-D squared transform of f (stride `stride` in `data`, n samples), in place. Samples with
/// f = +inf are not sites (skipped, so no inf - inf arises). v (n) and z (n + 1) are scratch.
inline void fh_transform_1d(float* data, Index n, Index stride, double* f, Index* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (Index q = 0; q < n; ++q) f[q] = data[q * stride];
  Index k = -1;  // index of the rightmost parabola of the envelope
  for (Index q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = f[q] + double(q) * double(q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // Intersection with the rightmost parabola; pop those that the new one hides.
    double s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    while (s <= z[k]) {
      --k;
      s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // no site on this line: it stays +inf
  Index j = 0;
  for (Index q = 0; q < n; ++q) {
    while (z[j + 1] < double(q)) ++j;
    const double dq = double(q - v[j]);
    data[q * stride] = static_cast<float>(dq * dq + f[v[j]]);
  }
}

}  // namespace detail

/// Exact squared EDT in voxel units, in place: `f` holds 0 at sites and +inf elsewhere (any
/// finite values are allowed: it is the transform of a sampled function). Afterwards f(x) is
/// min over y of |x - y|^2 + f_in(y); +inf stays only if there was no finite sample at all.
/// Squared distances are integers below 2^24 for grids up to ~2300 voxels a side, exact in float.
inline void squared_distance_transform(std::vector<float>& f, const GridDims& dims) {
  check(dims.minCoeff() >= 1, "squared_distance_transform: dims must be >= 1, got (", dims(0), ", ", dims(1), ", ",
        dims(2), ")");
  check_size(static_cast<Index>(f.size()), dims.prod(), "squared_distance_transform: f (dims.prod() voxels)");
  const Index n_max = dims.maxCoeff();
  std::vector<double> f_line(static_cast<std::size_t>(n_max)), z(static_cast<std::size_t>(n_max + 1));
  std::vector<Index> v(static_cast<std::size_t>(n_max));
  const Index nx = dims(0), ny = dims(1), nz = dims(2);
  for (Index zi = 0; zi < nz; ++zi)  // along x (contiguous)
    for (Index y = 0; y < ny; ++y)
      detail::fh_transform_1d(f.data() + nx * (y + ny * zi), nx, 1, f_line.data(), v.data(), z.data());
  for (Index zi = 0; zi < nz; ++zi)  // along y
    for (Index x = 0; x < nx; ++x)
      detail::fh_transform_1d(f.data() + x + nx * ny * zi, ny, nx, f_line.data(), v.data(), z.data());
  for (Index y = 0; y < ny; ++y)  // along z
    for (Index x = 0; x < nx; ++x)
      detail::fh_transform_1d(f.data() + x + nx * y, nz, nx * ny, f_line.data(), v.data(), z.data());
}

/// Signed EDT of an occupancy grid (nonzero = occupied) in voxel units, zero level on voxel
/// faces (see the header comment). Values are capped at +-diagonal when a side has no voxel.
inline std::vector<float> signed_distance_transform(const std::vector<std::uint8_t>& occupied, const GridDims& dims) {
  check(dims.minCoeff() >= 1, "signed_distance_transform: dims must be >= 1, got (", dims(0), ", ", dims(1), ", ",
        dims(2), ")");
  check_size(static_cast<Index>(occupied.size()), dims.prod(), "signed_distance_transform: occupancy (dims.prod() voxels)");
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::size_t n = occupied.size();
  std::vector<float> out(n), in(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = occupied[i] ? 0.0f : kInf;  // sites for the distance of free voxels
    in[i] = occupied[i] ? kInf : 0.0f;   // sites for the depth of occupied voxels
  }
  squared_distance_transform(out, dims);
  squared_distance_transform(in, dims);
  const double cap = std::sqrt(double(dims(0) * dims(0) + dims(1) * dims(1) + dims(2) * dims(2)));
  for (std::size_t i = 0; i < n; ++i) {
    if (occupied[i]) {
      const double d = in[i] == kInf ? cap : std::sqrt(double(in[i])) - 0.5;
      out[i] = static_cast<float>(-d);
    } else {
      const double d = out[i] == kInf ? cap : std::sqrt(double(out[i])) - 0.5;
      out[i] = static_cast<float>(d);
    }
  }
  return out;
}

}  // namespace motiongen::collision
