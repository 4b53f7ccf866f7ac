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
//
// Speed (issue 13). Each pass is a set of independent 1-D lines, so FieldBuildOptions::threads
// splits every pass's lines into contiguous ranges, one per thread; every line is computed by
// the same code whatever the split, so the result is the serial one bit for bit (tested). For a
// binary image the x pass is the distance to the nearest site along the row (two sweeps, the
// same value FH gives); the inside transform runs only over the box of occupied voxels grown by
// one voxel; lines without a site, and y passes of slices without one, are skipped.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

/// Voxel counts along x, y, z; linear index x + nx * (y + ny * z) (x fastest).
using GridDims = Eigen::Array<Index, 3, 1>;

/// How a distance field is built. threads: how many threads run each EDT pass (and the
/// lower-bound table); 1 runs everything on the calling thread. Any count gives the same field.
struct FieldBuildOptions {
  /// Most threads a build accepts: a larger count is a mistake (each pass starts its threads).
  static constexpr int kMaxThreads = 256;
  int threads = 1;
};

/// Throws a motiongen::Error naming `where` (streamed parts) unless 1 <= threads <= kMaxThreads.
template <class... Where>
void check_build_options(const FieldBuildOptions& options, const Where&... where) {
  check(options.threads >= 1, where..., ": FieldBuildOptions::threads must be >= 1, got ", options.threads);
  check(options.threads <= FieldBuildOptions::kMaxThreads, where..., ": FieldBuildOptions::threads must be <= ",
        FieldBuildOptions::kMaxThreads, ", got ", options.threads);
}

namespace detail {

/// Runs body(begin, end, worker) over [0, count) cut into min(threads, count) contiguous ranges,
/// range 0 on the calling thread. The body must not throw (its scratch is allocated before).
template <class Body>
void parallel_ranges(Index count, int threads, const Body& body) {
  const Index t = std::max<Index>(1, std::min<Index>(threads, count));
  if (t == 1) {
    body(Index(0), count, 0);
    return;
  }
  std::vector<std::jthread> workers;
  workers.reserve(static_cast<std::size_t>(t - 1));
  auto range_begin = [&](Index w) { return count * w / t; };
  for (Index w = 1; w < t; ++w)
    workers.emplace_back([&body, w, b = range_begin(w), e = range_begin(w + 1)] { body(b, e, int(w)); });
  body(Index(0), range_begin(1), 0);
}  // the jthreads join here

/// 1-D squared transform of f (stride `stride` in `data`, n samples), in place. Samples with
/// f = +inf are not sites (skipped, so no inf - inf arises). For the parabolas of the envelope,
/// v, fk (f), gk (f + v^2), zn and zd (the boundaries) are scratch of n (+ 1) entries. Returns
/// false when the line has no site (it stays +inf, untouched).
///
/// The envelope's boundaries are kept as fractions zn / zd (zd > 0) and compared by cross
/// multiplication instead of FH's division: a division's latency sat on the critical path of
/// every insertion. For integer samples (every EDT of a binary image) numerators and products are
/// integers far below 2^53, so each comparison is exact and the result is the exact minimum.
inline bool fh_transform_1d(float* data, Index n, Index stride, Index* v, double* fk, double* gk, double* zn,
                            double* zd) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parabola q meets parabola r < q at s = (g(q) - g(r)) / 2(q - r), g(p) = f(p) + p^2.
  Index k = -1;  // index of the rightmost parabola of the envelope
  for (Index q = 0; q < n; ++q) {
    const float x = data[q * stride];
    if (x == std::numeric_limits<float>::infinity()) continue;
    const double fq = x, gq = fq + double(q) * double(q);
    if (k < 0) {
      k = 0;
      v[0] = q, fk[0] = fq, gk[0] = gq;
      zn[0] = -kInf, zd[0] = 1;
      zn[1] = kInf, zd[1] = 1;
      continue;
    }
    // Intersection with the rightmost parabola; pop those that the new one hides (s <= z[k]).
    double num = gq - gk[k], den = 2.0 * double(q - v[k]);
    while (num * zd[k] <= zn[k] * den) {
      --k;
      num = gq - gk[k], den = 2.0 * double(q - v[k]);
    }
    ++k;
    v[k] = q, fk[k] = fq, gk[k] = gq;
    zn[k] = num, zd[k] = den;
    zn[k + 1] = kInf, zd[k + 1] = 1;
  }
  if (k < 0) return false;
  // Read the envelope off segment by segment: parabola j serves the q with z[j] <= q <= z[j + 1]
  // (FH's reading; a tie goes to the left one), i.e. up to floor(z[j + 1]). For integer samples
  // the quotient's floor is exact (the fraction is at least 1 / zd away from the next integer).
  // The loop over a segment has no branch, so the compiler vectorizes it.
  Index q = 0;
  for (Index j = 0; j <= k && q < n; ++j) {
    const double last = j == k ? double(n) : std::floor(zn[j + 1] / zd[j + 1]) + 1;
    const Index end = static_cast<Index>(std::clamp(last, 0.0, double(n)));  // clamped before the cast
    const double vj = double(v[j]), fv = fk[j];
    for (; q < end; ++q) {
      const double dq = double(q) - vj;
      data[q * stride] = static_cast<float>(dq * dq + fv);
    }
  }
  return true;
}

/// Lines of the y and z passes are gathered this many at a time (neighbouring x) into a
/// contiguous tile: each cache line and page of the grid is then read once per tile, not once
/// per line (the z lines of a 2 m grid at 1 cm are 160 KB apart).
inline constexpr Index kTileLines = 16;

/// Scratch of one thread: the 1-D transform's buffers for lines up to n samples, and a tile.
struct LineScratch {
  explicit LineScratch(Index n)
      : fk(static_cast<std::size_t>(n)),
        gk(static_cast<std::size_t>(n)),
        zn(static_cast<std::size_t>(n + 1)),
        zd(static_cast<std::size_t>(n + 1)),
        v(static_cast<std::size_t>(n)),
        tile(static_cast<std::size_t>(n * kTileLines)) {}
  std::vector<double> fk, gk, zn, zd;
  std::vector<Index> v;
  std::vector<float> tile;
};

inline std::vector<LineScratch> make_line_scratch(const GridDims& dims, int threads) {
  return std::vector<LineScratch>(static_cast<std::size_t>(threads), LineScratch(dims.maxCoeff()));
}

/// No work after a line's transform (see transform_axis).
struct NoFinish {
  static constexpr bool kActive = false;
  void operator()(float*, Index) const {}
};

/// The 1-D transform of every line along y (axis 1) or z (axis 2), on `threads` threads: the
/// outer index (z for y lines, y for z lines) split into contiguous ranges; `skip_outer(o)` true
/// says that outer slice holds no site and is left as it is. `finish(samples, count)`, when
/// active, maps every sample of a transformed tile to its final value before the tile is written
/// back, while it is in cache.
template <class Skip, class Finish = NoFinish>
void transform_axis(float* f, const GridDims& dims, int axis, int threads, std::vector<LineScratch>& scratch,
                    const Skip& skip_outer, const Finish& finish = {}) {
  const Index nx = dims(0), ny = dims(1), nz = dims(2);
  const Index n = axis == 1 ? ny : nz, stride = axis == 1 ? nx : nx * ny;
  const Index outer = axis == 1 ? nz : ny, outer_stride = axis == 1 ? nx * ny : nx;
  parallel_ranges(outer, threads, [&](Index o0, Index o1, int w) {
    LineScratch& s = scratch[static_cast<std::size_t>(w)];
    for (Index o = o0; o < o1; ++o) {
      if (skip_outer(o)) continue;
      float* base = f + o * outer_stride;
      for (Index x0 = 0; x0 < nx; x0 += kTileLines) {
        const Index lines = std::min(kTileLines, nx - x0);
        // The tile keeps the grid's order (sample q of line l at q * lines + l), so that gathering
        // and scattering are contiguous copies; its n * lines floats stay in L1.
        float* tile = s.tile.data();
        for (Index q = 0; q < n; ++q) std::copy_n(base + x0 + q * stride, lines, tile + q * lines);
        bool changed = Finish::kActive;
        for (Index l = 0; l < lines; ++l)
          changed |= fh_transform_1d(tile + l, n, lines, s.v.data(), s.fk.data(), s.gk.data(), s.zn.data(), s.zd.data());
        if constexpr (Finish::kActive) finish(tile, n * lines);
        if (!changed) continue;
        for (Index q = 0; q < n; ++q) std::copy_n(tile + q * lines, lines, base + x0 + q * stride);
      }
    }
  });
}

/// The last step of the outside transform, on one line: signed values in metres as if every
/// voxel were free (square roots through Eigen, which vectorizes them; std::sqrt in a loop does
/// not, because of errno; both give the correctly rounded root).
struct FreeValues {
  static constexpr bool kActive = true;
  double cap;
  float scale;
  void operator()(float* samples, Index count) const {
    constexpr Index kChunk = 64;
    Eigen::Array<double, kChunk, 1> d;
    for (Index c = 0; c < count; c += kChunk) {
      const Index len = std::min(kChunk, count - c);
      Eigen::Map<Eigen::ArrayXf> x(samples + c, len);
      d.head(len) = x.cast<double>().sqrt() - 0.5;
      d.head(len) = (x == std::numeric_limits<float>::infinity()).select(cap, d.head(len));
      x = d.head(len).cast<float>() * scale;
    }
  }
};

/// For each x row (index y + ny z) of a binary image: the first and one past the last occupied
/// voxel (first == nx: none).
struct RowSpan {
  Index first = 0, last = 0;
};

/// Squared distance along each row to the nearest site of one kind (sites[q] == site_value),
/// +inf without one; FH on a 0/+inf row gives the same values, (q - nearest site)^2 in double.
inline void nearest_site_row(const std::uint8_t* o, Index nx, bool site_value, float* out) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Index last = -1;  // forward sweep: the last site at or before q
  for (Index q = 0; q < nx; ++q) {
    if ((o[q] != 0) == site_value) last = q;
    const double a = double(q - last);
    out[q] = last < 0 ? kInf : static_cast<float>(a * a);
  }
  Index next = -1;  // backward sweep: the first site at or after q, if nearer
  for (Index q = nx - 1; q >= 0; --q) {
    if ((o[q] != 0) == site_value) next = q;
    if (next >= 0) {
      const double a = double(next - q);
      out[q] = std::min(out[q], static_cast<float>(a * a));
    }
  }
}

/// The signed transform of `occupied` into `result` (dims.prod() floats), each value times
/// `scale` (in float, after rounding the voxel-unit value to float: 1 keeps voxel units).
///
/// Both transforms are exact on integer squared distances, so how the work is cut changes no
/// bit. The outside transform runs over the whole grid; slices with no site skip the y pass.
/// The inside transform (depth of occupied voxels) runs only over the box of occupied voxels
/// grown by one voxel (clipped to the grid): the nearest free voxel of an occupied one lies in
/// it, since projecting any free voxel onto that box gives a free voxel at most as far.
inline void signed_distance_transform_into(const std::vector<std::uint8_t>& occupied, const GridDims& dims,
                                           float* result, float scale, int threads) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const Index nx = dims(0), ny = dims(1), nz = dims(2), rows = ny * nz;
  const std::uint8_t* occ = occupied.data();
  float* out = result;  // the outside transform is computed in place in the result
  std::vector<LineScratch> scratch = make_line_scratch(dims, threads);
  // x pass of the outside transform, and each row's occupied span.
  std::vector<RowSpan> spans(static_cast<std::size_t>(rows));
  parallel_ranges(rows, threads, [&](Index r0, Index r1, int) {
    for (Index r = r0; r < r1; ++r) {
      const std::uint8_t* o = occ + nx * r;
      RowSpan& span = spans[static_cast<std::size_t>(r)];
      span.first = std::find_if(o, o + nx, [](std::uint8_t c) { return c != 0; }) - o;
      span.last = nx;
      while (span.last > span.first && o[span.last - 1] == 0) --span.last;
      if (span.first == nx) std::fill(out + nx * r, out + nx * (r + 1), kInf);
      else nearest_site_row(o, nx, true, out + nx * r);
    }
  });
  // The box of occupied voxels, from the spans (serial: one entry a row).
  Index lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};  // inclusive
  std::vector<std::uint8_t> slab_has_site(static_cast<std::size_t>(nz), 0);
  for (Index zi = 0; zi < nz; ++zi)
    for (Index y = 0; y < ny; ++y) {
      const RowSpan& span = spans[static_cast<std::size_t>(y + ny * zi)];
      if (span.first == nx) continue;
      slab_has_site[static_cast<std::size_t>(zi)] = 1;
      lo[0] = std::min(lo[0], span.first);
      hi[0] = std::max(hi[0], span.last - 1);
      lo[1] = std::min(lo[1], y), hi[1] = std::max(hi[1], y);
      lo[2] = std::min(lo[2], zi), hi[2] = std::max(hi[2], zi);
    }
  transform_axis(out, dims, 1, threads, scratch, [&](Index zi) { return slab_has_site[static_cast<std::size_t>(zi)] == 0; });
  // The z pass ends the outside transform: each line's signed values are made in the tile
  // (occupied voxels read as free here and are overwritten below).
  const double cap = std::sqrt(double(nx * nx + ny * ny + nz * nz));
  transform_axis(out, dims, 2, threads, scratch, [](Index) { return false; }, FreeValues{cap, scale});
  // The inside transform over the grown box (nothing when no voxel is occupied).
  std::vector<float> in;
  GridDims sub = GridDims::Zero();
  Index off[3] = {0, 0, 0};
  if (hi[0] >= 0) {
    for (int a = 0; a < 3; ++a) {
      off[a] = std::max<Index>(lo[a] - 1, 0);
      sub(a) = std::min<Index>(hi[a] + 1, dims(a) - 1) - off[a] + 1;
    }
    in.resize(static_cast<std::size_t>(sub.prod()));
    parallel_ranges(sub(1) * sub(2), threads, [&](Index r0, Index r1, int) {
      for (Index r = r0; r < r1; ++r) {
        const Index y = off[1] + r % sub(1), zi = off[2] + r / sub(1);
        nearest_site_row(occ + off[0] + nx * (y + ny * zi), sub(0), false, in.data() + sub(0) * r);
      }
    });
    transform_axis(in.data(), sub, 1, threads, scratch, [](Index) { return false; });
    transform_axis(in.data(), sub, 2, threads, scratch, [](Index) { return false; });
    // Occupied voxels: minus their depth.
    parallel_ranges(sub(1) * sub(2), threads, [&](Index r0, Index r1, int) {
      for (Index r = r0; r < r1; ++r) {
        const Index row = off[0] + nx * ((off[1] + r % sub(1)) + ny * (off[2] + r / sub(1)));
        const float* d2 = in.data() + sub(0) * r;
        for (Index x = 0; x < sub(0); ++x) {
          if (!occ[row + x]) continue;
          const double d = d2[x] == kInf ? cap : std::sqrt(double(d2[x])) - 0.5;
          out[row + x] = static_cast<float>(-d) * scale;
        }
      }
    });
  }
}

}  // namespace detail

/// Exact squared EDT in voxel units, in place: `f` holds 0 at sites and +inf elsewhere (any
/// finite values are allowed: it is the transform of a sampled function). Afterwards f(x) is
/// min over y of |x - y|^2 + f_in(y); +inf stays only if there was no finite sample at all.
/// Squared distances are integers below 2^24 for grids up to ~2300 voxels a side, exact in float.
inline void squared_distance_transform(std::vector<float>& f, const GridDims& dims,
                                       const FieldBuildOptions& options = {}) {
  check(dims.minCoeff() >= 1, "squared_distance_transform: dims must be >= 1, got (", dims(0), ", ", dims(1), ", ",
        dims(2), ")");
  check_size(static_cast<Index>(f.size()), dims.prod(), "squared_distance_transform: f (dims.prod() voxels)");
  check_build_options(options, "squared_distance_transform: options");
  std::vector<detail::LineScratch> scratch = detail::make_line_scratch(dims, options.threads);
  const Index nx = dims(0);
  detail::parallel_ranges(dims(1) * dims(2), options.threads, [&](Index r0, Index r1, int w) {  // along x
    detail::LineScratch& s = scratch[static_cast<std::size_t>(w)];
    for (Index r = r0; r < r1; ++r)
      detail::fh_transform_1d(f.data() + nx * r, nx, 1, s.v.data(), s.fk.data(), s.gk.data(), s.zn.data(), s.zd.data());
  });
  detail::transform_axis(f.data(), dims, 1, options.threads, scratch, [](Index) { return false; });
  detail::transform_axis(f.data(), dims, 2, options.threads, scratch, [](Index) { return false; });
}

/// Signed EDT of an occupancy grid (nonzero = occupied) in voxel units, zero level on voxel
/// faces (see the header comment). Values are capped at +-diagonal when a side has no voxel.
inline std::vector<float> signed_distance_transform(const std::vector<std::uint8_t>& occupied, const GridDims& dims,
                                                    const FieldBuildOptions& options = {}) {
  check(dims.minCoeff() >= 1, "signed_distance_transform: dims must be >= 1, got (", dims(0), ", ", dims(1), ", ",
        dims(2), ")");
  check_size(static_cast<Index>(occupied.size()), dims.prod(), "signed_distance_transform: occupancy (dims.prod() voxels)");
  check_build_options(options, "signed_distance_transform: options");
  std::vector<float> result(occupied.size());
  detail::signed_distance_transform_into(occupied, dims, result.data(), 1.0f, options.threads);
  return result;
}

}  // namespace motiongen::collision
