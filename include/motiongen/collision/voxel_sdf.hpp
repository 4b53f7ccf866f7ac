// VoxelSdf: a signed distance field sampled on a posed voxel grid, built from an occupancy grid
// by the exact signed EDT (edt.hpp) and queried by trilinear interpolation.
//
// Samples sit at voxel centres (the zero level on voxel faces, edt.hpp). A query maps the world
// point into the grid frame, u = (p_G - c_000) / h, and interpolates the 8 surrounding samples;
// the gradient is the interpolant's exact gradient from the same 8 samples (collision-notes.md
// sec. 2.1), rotated back into the world and computed only when asked. Trilinear interpolation
// is C0: the gradient jumps across the planes through voxel centres.
//
// Domain: the grid's region. In the outer half voxel (between the border faces and the first
// sample plane) the value is held constant along the outward axis (that gradient component is 0).
// A point outside the region reads kOutsideDistance (sdf.hpp) with a zero gradient; batched
// queries count such points in SdfQueryStats::outside_count, and validity checks treat them as
// in collision.
//
// Lower bounds: the field also keeps, per block of B^3 voxels (B = block_size(), a power of two,
// 4 by default), the minimum of the samples that any point in the block interpolates from. A
// trilinear value is a convex combination of its 8 samples, so lower_bound(p) <= distance(p)
// exactly, from one load of a table 1/B^3 the size of the field (8 M voxels at B = 4: 125 k
// floats). The collision report uses it to skip the exact query for spheres that cannot be the
// closest or penetrate. Larger blocks: a smaller table, looser bounds, more exact queries
// (bench_collision_report, BM_TwoFields112_BlockSize: 4 was fastest on the shelf scene).
//
// lower_bounds() runs the batch through a branch-free kernel, in chunks of 16 points for double
// (32 for float), that the compiler vectorizes (bench_collision_report, BM_LowerBounds112).
//
// Values are stored as float (4 bytes a voxel; 6 M voxels for a 2 x 2 x 1.5 m scene at 1 cm take
// 24 MB), in a buffer on transparent huge pages where the OS offers them (detail::SampleBuffer);
// float holds them to < 0.2 um over a few metres. Queries compute in S.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <span>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/voxel_grid.hpp"

namespace motiongen::collision {

namespace detail {

/// The samples of a field: one float array, aligned to 2 MiB when it is at least that large and,
/// on Linux, marked for transparent huge pages (madvise). A scene field is tens of megabytes and
/// the exact queries land anywhere in it: on 4 KiB pages nearly every query misses the TLB.
/// Where huge pages are unavailable it is an ordinary aligned array.
class SampleBuffer {
 public:
  SampleBuffer() = default;
  /// n samples, not initialized (the EDT writes every one).
  [[nodiscard]] static SampleBuffer uninitialized(std::size_t n) { return SampleBuffer(n); }
  explicit SampleBuffer(const std::vector<float>& v) : SampleBuffer(v.size()) {
    std::copy(v.begin(), v.end(), data_.get());
  }
  SampleBuffer(const SampleBuffer& o) : SampleBuffer(o.size_) { std::copy(o.begin(), o.end(), data_.get()); }
  SampleBuffer& operator=(const SampleBuffer& o) {
    if (this != &o) *this = SampleBuffer(o);
    return *this;
  }
  SampleBuffer(SampleBuffer&& o) noexcept : data_(std::move(o.data_)), size_(std::exchange(o.size_, 0)) {}
  SampleBuffer& operator=(SampleBuffer&& o) noexcept {
    data_ = std::move(o.data_);
    size_ = std::exchange(o.size_, 0);
    return *this;
  }
  ~SampleBuffer() = default;

  [[nodiscard]] const float* data() const { return data_.get(); }
  [[nodiscard]] float* data() { return data_.get(); }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] const float* begin() const { return data_.get(); }
  [[nodiscard]] const float* end() const { return data_.get() + size_; }
  float& operator[](std::size_t i) { return data_[i]; }
  const float& operator[](std::size_t i) const { return data_[i]; }

 private:
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  struct Free {
    void operator()(float* p) const { std::free(p); }
  };
  explicit SampleBuffer(std::size_t n) : size_(n) {
    const std::size_t bytes = std::max<std::size_t>(n * sizeof(float), 64);
    const bool huge = bytes >= kHugePage;
    const std::size_t align = huge ? kHugePage : 64;
    const std::size_t rounded = (bytes + align - 1) / align * align;  // aligned_alloc needs a multiple
    void* p = std::aligned_alloc(align, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (huge) (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure leaves 4 KiB pages
#endif
    data_.reset(static_cast<float*>(p));
  }
  std::unique_ptr<float[], Free> data_;
  std::size_t size_ = 0;
};

}  // namespace detail

/// What a field returns outside its region. kCollision: kOutsideDistance, counted in
/// outside_count (a scene's environment: nothing is known there). kLowerBound: a conservative
/// distance, dist(p, region) + the smallest sample on the region's border layer, for fields whose
/// obstacles all lie inside the region (the robot's static body): the segment from p to the
/// nearest obstacle point crosses the border, so the true distance is at least that. Not counted.
/// lower_bound() and lower_bounds() there use the largest per-axis distance to the region instead
/// of the Euclidean one (looser, and no square root in the vectorized pass).
enum class OutsidePolicy { kCollision, kLowerBound };

template <class S = double>
class VoxelSdf {
 public:
  using Scalar = S;
  static constexpr const char* kName = "VoxelSdf";

  /// Builds the field of `grid`'s occupancy: two exact EDTs, O(voxels). `block_size` (a power of
  /// two, 2 to 64) sets the lower-bound blocks; `options.threads` threads run the EDT passes and
  /// the lower-bound table (the field is the same for any count).
  explicit VoxelSdf(const OccupancyGrid<S>& grid, Index block_size = 4, const FieldBuildOptions& options = {})
      : geometry_(grid.geometry()) {
    check(block_size >= 2 && block_size <= 64 && (block_size & (block_size - 1)) == 0,
          "VoxelSdf: block_size must be a power of two in [2, 64], got ", block_size);
    check_build_options(options, "VoxelSdf: options");
    block_ = block_size;
    while ((Index(1) << block_shift_) < block_) ++block_shift_;
    const float h = static_cast<float>(geometry_.resolution());
    // Straight into the sample buffer, in metres: no copy of the 4-byte-a-voxel field.
    values_ = detail::SampleBuffer::uninitialized(grid.occupancy().size());
    detail::signed_distance_transform_into(grid.occupancy(), geometry_.dims(), values_.data(), h, options.threads);
    c000_G_ = geometry_.centre_G(0, 0, 0);
    inv_h_ = S(1) / geometry_.resolution();
    // u = A p_W + b maps a world point to voxel-centre coordinates in one affine step.
    A_ = geometry_.inverse_pose().R * inv_h_;
    b_ = (geometry_.inverse_pose().p - c000_G_) * inv_h_;
    axis_aligned_ = geometry_.pose().R == Matrix3<S>::Identity();
    for (int a = 0; a < 3; ++a) {
      hi_(a) = S(geometry_.dims()(a)) - S(0.5);
      last_(a) = geometry_.dims()(a) - 2;
    }
    build_block_minima(options.threads);
    border_min_ = compute_border_min();
  }

  /// The same field, built with `options` (threads) and the default blocks.
  VoxelSdf(const OccupancyGrid<S>& grid, const FieldBuildOptions& options) : VoxelSdf(grid, 4, options) {}

  [[nodiscard]] OutsidePolicy outside_policy() const { return policy_; }
  void set_outside_policy(OutsidePolicy policy) { policy_ = policy; }

  /// Side of the lower-bound blocks, in voxels.
  [[nodiscard]] Index block_size() const { return block_; }

  /// A value <= distance(p_W) (exact lower bound of the interpolated field), from the block
  /// minima; kOutsideDistance outside the region, like distance(). Unchecked point: finite.
  template <class D>
  [[nodiscard]] S lower_bound(const Eigen::MatrixBase<D>& p_W) const {
    const Vector3<S> u = to_grid(p_W);
    Index b[3];
    for (int a = 0; a < 3; ++a) {
      if (!(u(a) >= S(-0.5) && u(a) <= hi_(a)))
        return policy_ == OutsidePolicy::kLowerBound ? outside_lower_bound(p_W) : kOutsideDistance<S>;
      // u in [-1/2, n - 1/2]: the base sample is floor(u) clamped to [0, n - 2].
      const Index i0 = std::clamp<Index>(static_cast<Index>(u(a)), 0, last_(a));
      b[a] = i0 >> block_shift_;
    }
    return S(block_min_[static_cast<std::size_t>(b[0] + block_dims_(0) * (b[1] + block_dims_(1) * b[2]))]);
  }

  /// lower_bound() of every column of P_W (3 x N) into lb (N entries). Outside the region:
  /// kOutsideDistance, or the border bound under OutsidePolicy::kLowerBound. Unchecked points
  /// (finite), checked sizes. Points go through in chunks of kBoundChunk, each step a loop over the
  /// chunk with no branch, so that the compiler vectorizes it (the block table is small enough to
  /// stay in cache: the pass is bound by arithmetic, not memory).
  void lower_bounds(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> lb) const {
    check_size(lb.size(), P_W.cols(), kName, "::lower_bounds: output lb");
    batched_bounds(P_W, lb.data());
  }

  /// Asks the cache for the samples distance(p_W) reads (the four lines of its 8-sample
  /// stencil), so that several queries known in advance overlap their memory latency. No effect
  /// on any result; nothing for a point outside the region.
  template <class D>
  void prefetch(const Eigen::MatrixBase<D>& p_W) const {
#if defined(__GNUC__)
    const Vector3<S> u = to_grid(p_W);
    const GridDims& n = geometry_.dims();
    Index i[3];
    for (int a = 0; a < 3; ++a) {
      if (!(u(a) >= S(-0.5) && u(a) <= hi_(a))) return;
      i[a] = std::min<Index>(static_cast<Index>(std::max(u(a), S(0))), last_(a));
    }
    const Index sy = n(0), sz = n(0) * n(1);
    const float* c = values_.data() + (i[0] + sy * i[1] + sz * i[2]);
    __builtin_prefetch(c);
    __builtin_prefetch(c + sy);
    __builtin_prefetch(c + sz);
    __builtin_prefetch(c + sy + sz);
#else
    (void)p_W;
#endif
  }

  [[nodiscard]] const GridGeometry<S>& geometry() const { return geometry_; }
  [[nodiscard]] S resolution() const { return geometry_.resolution(); }
  /// The sample at voxel (i, j, k) in metres (zero level on faces: +-h/2 next to a surface).
  [[nodiscard]] S value(Index i, Index j, Index k) const {
    const GridDims& n = geometry_.dims();
    check(i >= 0 && j >= 0 && k >= 0 && i < n(0) && j < n(1) && k < n(2), "VoxelSdf::value: voxel (", i, ", ", j,
          ", ", k, ") outside dims (", n(0), ", ", n(1), ", ", n(2), ")");
    return S(values_[static_cast<std::size_t>(geometry_.index(i, j, k))]);
  }
  /// Every sample in metres, x fastest (GridGeometry::index).
  [[nodiscard]] std::span<const float> values() const { return {values_.data(), values_.size()}; }
  [[nodiscard]] bool contains(const Vector3<S>& p_W) const { return geometry_.contains(p_W); }

  [[nodiscard]] S distance(const Vector3<S>& p_W, Vector3<S>* grad_W = nullptr) const {
    detail::check_query_point(p_W, kName);
    bool outside = false;
    return eval(p_W, grad_W, outside);
  }

  /// distance() without the finiteness check, for callers that validated their points (the
  /// collision report computes centres from a checked configuration).
  template <class D>
  [[nodiscard]] S distance_unchecked(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W = nullptr) const {
    bool outside = false;
    return eval(p_W, grad_W, outside);
  }

  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d) const {
    detail::check_batch<S>(P_W, d.size(), kName);
    SdfQueryStats stats;
    for (Index c = 0; c < P_W.cols(); ++c) {
      bool outside = false;
      d(c) = eval(P_W.col(c), nullptr, outside);
      stats.outside_count += outside;
    }
    return stats;
  }

  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d,
                          Eigen::Ref<Matrix3X<S>> G_W) const {
    detail::check_batch<S>(P_W, d.size(), kName);
    check_size(G_W.cols(), P_W.cols(), kName, "::distances: gradients G_W (columns)");
    SdfQueryStats stats;
    Vector3<S> g;
    for (Index c = 0; c < P_W.cols(); ++c) {
      bool outside = false;
      d(c) = eval(P_W.col(c), &g, outside);
      G_W.col(c) = g;
      stats.outside_count += outside;
    }
    return stats;
  }

  [[nodiscard]] AlignedBox3<S> bounds() const { return geometry_.bounds(); }

 private:
  template <class D>
  S eval(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W, bool& outside) const {
    const Vector3<S> u = to_grid(p_W);
    const GridDims& n = geometry_.dims();
    Eigen::Array<Index, 3, 1> i0;
    Vector3<S> f;
    bool held[3];
    for (int a = 0; a < 3; ++a) {
      const S top = S(n(a) - 1);
      // The region is u in [-1/2, n - 1/2]; the negated test also catches NaN.
      if (!(u(a) >= S(-0.5) && u(a) <= top + S(0.5))) {
        if (policy_ == OutsidePolicy::kLowerBound) return outside_bound(p_W, grad_W);
        outside = true;
        if (grad_W != nullptr) grad_W->setZero();
        return kOutsideDistance<S>;
      }
      const S uc = std::clamp(u(a), S(0), top);
      held[a] = uc != u(a);
      i0(a) = std::min<Index>(static_cast<Index>(uc), n(a) - 2);
      f(a) = uc - S(i0(a));
    }
    const Index sx = 1, sy = n(0), sz = n(0) * n(1);
    const float* c = values_.data() + (i0(0) + sy * (i0(1) + n(1) * i0(2)));
    const S c000 = c[0], c100 = c[sx], c010 = c[sy], c110 = c[sx + sy];
    const S c001 = c[sz], c101 = c[sx + sz], c011 = c[sy + sz], c111 = c[sx + sy + sz];
    const S fx = f(0), fy = f(1), fz = f(2);
    // Lerp along x, then y, then z.
    const S c00 = c000 + fx * (c100 - c000), c10 = c010 + fx * (c110 - c010);
    const S c01 = c001 + fx * (c101 - c001), c11 = c011 + fx * (c111 - c011);
    const S c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    if (grad_W != nullptr) {
      Vector3<S> g_G;
      g_G.x() = (S(1) - fz) * ((S(1) - fy) * (c100 - c000) + fy * (c110 - c010)) +
                fz * ((S(1) - fy) * (c101 - c001) + fy * (c111 - c011));
      g_G.y() = (S(1) - fz) * (c10 - c00) + fz * (c11 - c01);
      g_G.z() = c1 - c0;
      for (int a = 0; a < 3; ++a)
        if (held[a]) g_G(a) = S(0);
      *grad_W = geometry_.pose().R * (g_G * inv_h_);
    }
    return c0 + fz * (c1 - c0);
  }

  static constexpr Index kBoundChunk = 64 / static_cast<Index>(sizeof(S)) * 2;  // two cache lines of S

  // The batched bounds: points in chunks of kBoundChunk (a short tail padded with copies of the
  // last point), each chunk's steps loops without branches, so that the compiler vectorizes them
  // (the block table is small enough to stay in cache: the pass is bound by arithmetic).
  void batched_bounds(const Eigen::Ref<const Matrix3X<S>>& P_W, S* out) const {
    const Index n = P_W.cols(), stride = P_W.outerStride();
    const S* p = P_W.data();
    Index i = 0;
    // The common case, centres of a Matrix3X in a grid with the world's axes, gets its own kernel.
    if (stride == 3 && axis_aligned_)
      for (; i + kBoundChunk <= n; i += kBoundChunk) bound_chunk<3, true>(p + 3 * i, 3, out + i);
    else
      for (; i + kBoundChunk <= n; i += kBoundChunk) bound_chunk<0, false>(p + stride * i, stride, out + i);
    if (i == n) return;
    alignas(64) S q[3 * kBoundChunk];
    alignas(64) S tail[kBoundChunk];
    for (Index j = 0; j < kBoundChunk; ++j)
      for (int a = 0; a < 3; ++a) q[3 * j + a] = p[stride * std::min(i + j, n - 1) + a];
    if (axis_aligned_)
      bound_chunk<3, true>(q, 3, tail);
    else
      bound_chunk<3, false>(q, 3, tail);
    for (Index j = 0; i + j < n; ++j) out[i + j] = tail[j];
  }

  // The bounds of kBoundChunk points at p (column stride kStride, or `stride` when kStride is 0)
  // into out: the affine map into voxel coordinates, the clamped block index (floor(u) clamped to
  // [0, n - 2], shifted by the block side), the table loads, and the outside value where needed.
  // kAxisAligned: the grid's rotation is the identity, so the map is a scale and a shift.
  template <int kStride, bool kAxisAligned>
  void bound_chunk(const S* p, Index stride, S* out) const {
    constexpr Index W = kBoundChunk;
    const Index st = kStride > 0 ? kStride : stride;
    alignas(64) S u[3][W];
    alignas(64) std::int32_t k[W];
    alignas(64) float vf[W];
    alignas(64) S v[W];
    const S a00 = A_(0, 0), a01 = A_(0, 1), a02 = A_(0, 2), a10 = A_(1, 0), a11 = A_(1, 1), a12 = A_(1, 2);
    const S a20 = A_(2, 0), a21 = A_(2, 1), a22 = A_(2, 2), b0 = b_(0), b1 = b_(1), b2 = b_(2);
    const S s = inv_h_;
    for (Index j = 0; j < W; ++j) {
      const S x = p[st * j], y = p[st * j + 1], z = p[st * j + 2];
      if constexpr (kAxisAligned) {
        u[0][j] = s * x + b0;
        u[1][j] = s * y + b1;
        u[2][j] = s * z + b2;
      } else {
        u[0][j] = a00 * x + a01 * y + a02 * z + b0;
        u[1][j] = a10 * x + a11 * y + a12 * z + b1;
        u[2][j] = a20 * x + a21 * y + a22 * z + b2;
      }
    }
    const S l0 = S(last_(0)), l1 = S(last_(1)), l2 = S(last_(2));
    const std::int32_t shift = static_cast<std::int32_t>(block_shift_);
    const std::int32_t bx = static_cast<std::int32_t>(block_dims_(0));
    const std::int32_t bxy = static_cast<std::int32_t>(block_dims_(0) * block_dims_(1));
    for (Index j = 0; j < W; ++j) {
      // Clamping before the conversion keeps it defined for points far outside.
      const std::int32_t kx = static_cast<std::int32_t>(std::min(std::max(u[0][j], S(0)), l0)) >> shift;
      const std::int32_t ky = static_cast<std::int32_t>(std::min(std::max(u[1][j], S(0)), l1)) >> shift;
      const std::int32_t kz = static_cast<std::int32_t>(std::min(std::max(u[2][j], S(0)), l2)) >> shift;
      k[j] = kx + bx * ky + bxy * kz;
    }
    const float* table = block_min_.data();
    // Unrolled scalar loads: faster than a vector gather instruction on current x86 cores (the
    // table lines of one configuration are in L1; a gather is micro-coded).
#pragma GCC unroll 16
    for (Index j = 0; j < W; ++j) vf[j] = table[k[j]];
    for (Index j = 0; j < W; ++j) v[j] = S(vf[j]);
    const S h0 = hi_(0), h1 = hi_(1), h2 = hi_(2), lo = S(-0.5);
    if (policy_ == OutsidePolicy::kLowerBound) {
      // Outside: the largest per-axis distance to the region (in voxels, times h) plus the border
      // minimum, a lower bound of the Euclidean one that distance() returns (no square root: a
      // loop of std::sqrt does not vectorize, because of errno).
      const S h = geometry_.resolution(), border = border_min_;
      for (Index j = 0; j < W; ++j) {
        const S ex = std::max(std::max(lo - u[0][j], u[0][j] - h0), S(0));
        const S ey = std::max(std::max(lo - u[1][j], u[1][j] - h1), S(0));
        const S ez = std::max(std::max(lo - u[2][j], u[2][j] - h2), S(0));
        const S e = std::max(std::max(ex, ey), ez);
        out[j] = e > S(0) ? e * h + border : v[j];
      }
    } else {
      for (Index j = 0; j < W; ++j) {
        // Bitwise &: no short-circuit branches in the loop.
        const bool inside = (u[0][j] >= lo) & (u[0][j] <= h0) & (u[1][j] >= lo) & (u[1][j] <= h1) &
                            (u[2][j] >= lo) & (u[2][j] <= h2);
        out[j] = inside ? v[j] : kOutsideDistance<S>;
      }
    }
  }

  // Block (bx, by, bz) covers base samples i0 in [B b, B b + B - 1] per axis; their stencils
  // read samples up to B b + B, clipped to the grid. Per (bz, by): the elementwise minimum of the
  // (B + 1)^2 rows of the block row (contiguous, vectorized), then of B + 1 entries per bx.
  void build_block_minima(int threads) {
    const GridDims& n = geometry_.dims();
    const Index B = block_;
    for (int a = 0; a < 3; ++a) block_dims_(a) = (n(a) - 2) / B + 1;  // base samples 0..n-2
    // lower_bounds() indexes the table in int32 (a grid of GridGeometry::kMaxVoxels has far fewer blocks).
    check(block_dims_.prod() < (Index(1) << 31), "VoxelSdf: ", block_dims_.prod(), " lower-bound blocks exceed int32");
    block_min_.assign(static_cast<std::size_t>(block_dims_.prod()), 0.0f);
    const auto t = static_cast<std::size_t>(std::max(1, threads));
    std::vector<std::vector<float>> row_min(t, std::vector<float>(static_cast<std::size_t>(n(0))));
    // Block layers split between threads: each writes its own entries of the table.
    detail::parallel_ranges(block_dims_(2), threads, [&](Index bz0, Index bz1, int w) {
      float* m = row_min[static_cast<std::size_t>(w)].data();
      for (Index bz = bz0; bz < bz1; ++bz)
        for (Index by = 0; by < block_dims_(1); ++by) {
          const Index z1 = std::min(n(2) - 1, B * bz + B), y1 = std::min(n(1) - 1, B * by + B);
          std::fill(m, m + n(0), std::numeric_limits<float>::infinity());
          for (Index k = B * bz; k <= z1; ++k)
            for (Index j = B * by; j <= y1; ++j) {
              const float* row = values_.data() + geometry_.index(0, j, k);
              for (Index i = 0; i < n(0); ++i) m[i] = std::min(m[i], row[i]);
            }
          float* out = block_min_.data() + block_dims_(0) * (by + block_dims_(1) * bz);
          for (Index bx = 0; bx < block_dims_(0); ++bx) {
            const Index x1 = std::min(n(0) - 1, B * bx + B);
            out[bx] = *std::min_element(m + B * bx, m + x1 + 1);
          }
        }
    });
  }

  template <class D>
  Vector3<S> to_grid(const Eigen::MatrixBase<D>& p_W) const {
    if (axis_aligned_) return p_W * inv_h_ + b_;
    return A_ * p_W + b_;
  }

  // Smallest sample on the region's outer layer of voxels.
  S compute_border_min() const {
    const GridDims& n = geometry_.dims();
    float m = std::numeric_limits<float>::infinity();
    for (Index k = 0; k < n(2); ++k)
      for (Index j = 0; j < n(1); ++j)
        for (Index i = 0; i < n(0); ++i) {
          if (!(i == 0 || j == 0 || k == 0 || i == n(0) - 1 || j == n(1) - 1 || k == n(2) - 1)) {
            i = n(0) - 2;  // jump to the far x face of this row
            continue;
          }
          m = std::min(m, values_[static_cast<std::size_t>(geometry_.index(i, j, k))]);
        }
    return S(m);
  }

  // OutsidePolicy::kLowerBound, for lower_bound(): the largest per-axis distance to the region plus
  // the border minimum (the same value as lower_bounds()).
  template <class D>
  S outside_lower_bound(const Eigen::MatrixBase<D>& p_W) const {
    const Vector3<S> u = to_grid(p_W);
    const Vector3<S> c = u.cwiseMax(S(-0.5)).cwiseMin(hi_);
    return (u - c).cwiseAbs().maxCoeff() * geometry_.resolution() + border_min_;
  }

  // OutsidePolicy::kLowerBound: distance to the region (in the grid frame) plus the border minimum;
  // its gradient points away from the region.
  template <class D>
  S outside_bound(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W) const {
    const Vector3<S> p_G = geometry_.inverse_pose() * p_W;
    const Vector3<S> hi = geometry_.max_G();
    const Vector3<S> excess = (p_G - p_G.cwiseMax(geometry_.min_G()).cwiseMin(hi));
    const S d = excess.norm();
    if (grad_W != nullptr) *grad_W = d > S(0) ? Vector3<S>(geometry_.pose().R * (excess / d)) : Vector3<S>::Zero();
    return d + border_min_;
  }

  GridGeometry<S> geometry_;
  detail::SampleBuffer values_;
  OutsidePolicy policy_ = OutsidePolicy::kCollision;
  S border_min_ = S(0);
  std::vector<float> block_min_;
  GridDims block_dims_ = GridDims::Zero();
  Index block_ = 4, block_shift_ = 0;
  Vector3<S> hi_ = Vector3<S>::Zero();           // n - 1/2 per axis: the region's top in u
  Eigen::Array<Index, 3, 1> last_ = GridDims::Zero();  // n - 2: the last base sample
  Vector3<S> c000_G_;
  S inv_h_ = S(1);
  Matrix3<S> A_ = Matrix3<S>::Identity();
  Vector3<S> b_ = Vector3<S>::Zero();
  bool axis_aligned_ = true;
};

static_assert(SignedDistanceField<VoxelSdf<double>>);
static_assert(SignedDistanceField<VoxelSdf<float>>);

}  // namespace motiongen::collision
