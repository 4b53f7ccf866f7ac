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
// Values are stored as float (4 bytes a voxel; 6 M voxels for a 2 x 2 x 1.5 m scene at 1 cm take
// 24 MB); float holds them to < 0.2 um over a few metres. Queries compute in S.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/voxel_grid.hpp"

namespace motiongen::collision {

/// What a field returns outside its region. kCollision: kOutsideDistance, counted in
/// outside_count (a scene's environment: nothing is known there). kLowerBound: a conservative
/// distance, dist(p, region) + the smallest sample on the region's border layer, for fields whose
/// obstacles all lie inside the region (the robot's static body): the segment from p to the
/// nearest obstacle point crosses the border, so the true distance is at least that. Not counted.
enum class OutsidePolicy { kCollision, kLowerBound };

template <class S = double>
class VoxelSdf {
 public:
  using Scalar = S;
  static constexpr const char* kName = "VoxelSdf";

  /// Builds the field of `grid`'s occupancy: two exact EDTs, O(voxels). `block_size` (a power of
  /// two, 2 to 64) sets the lower-bound blocks.
  explicit VoxelSdf(const OccupancyGrid<S>& grid, Index block_size = 4)
      : geometry_(grid.geometry()), values_(signed_distance_transform(grid.occupancy(), geometry_.dims())) {
    check(block_size >= 2 && block_size <= 64 && (block_size & (block_size - 1)) == 0,
          "VoxelSdf: block_size must be a power of two in [2, 64], got ", block_size);
    block_ = block_size;
    while ((Index(1) << block_shift_) < block_) ++block_shift_;
    const float h = static_cast<float>(geometry_.resolution());
    for (auto& v : values_) v *= h;  // voxel units -> metres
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
    build_block_minima();
    border_min_ = compute_border_min();
  }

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
        return policy_ == OutsidePolicy::kLowerBound ? outside_bound(p_W, nullptr) : kOutsideDistance<S>;
      // u in [-1/2, n - 1/2]: the base sample is floor(u) clamped to [0, n - 2].
      const Index i0 = std::clamp<Index>(static_cast<Index>(u(a)), 0, last_(a));
      b[a] = i0 >> block_shift_;
    }
    return S(block_min_[static_cast<std::size_t>(b[0] + block_dims_(0) * (b[1] + block_dims_(1) * b[2]))]);
  }

  /// lower_bound() of every column of P_W (3 x N) into lb (N entries), in one tight loop (the
  /// block table is small enough for the cache). Outside the region: kOutsideDistance, or the
  /// border bound under OutsidePolicy::kLowerBound. Unchecked points (finite), checked sizes.
  void lower_bounds(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> lb) const {
    check_size(lb.size(), P_W.cols(), kName, "::lower_bounds: output lb");
    const Index n = P_W.cols();
    const S* p = P_W.data();
    S* out = lb.data();
    // Locals, not members: the stores to `out` (doubles) could alias the double members, which
    // would make the compiler reload them on every iteration.
    const Matrix3<S> A = A_;
    const Vector3<S> b0 = b_, hi = hi_;
    const Index l0 = last_(0), l1 = last_(1), l2 = last_(2), shift = block_shift_;
    const Index bx = block_dims_(0), bxy = block_dims_(0) * block_dims_(1);
    const float* table = block_min_.data();
    const S h = geometry_.resolution(), border = border_min_;
    const bool bound_outside = policy_ == OutsidePolicy::kLowerBound;
    for (Index i = 0; i < n; ++i) {
      const Vector3<S> u = A * Eigen::Map<const Vector3<S>>(p + 3 * i) + b0;
      const Vector3<S> c = u.cwiseMax(S(-0.5)).cwiseMin(hi);
      const bool inside = c == u;
      // floor(u) clamped to [0, n - 2]: c >= -1/2, so truncating max(c, 0) is the floor.
      const Index k0 = std::min<Index>(static_cast<Index>(std::max(c(0), S(0))), l0) >> shift;
      const Index k1 = std::min<Index>(static_cast<Index>(std::max(c(1), S(0))), l1) >> shift;
      const Index k2 = std::min<Index>(static_cast<Index>(std::max(c(2), S(0))), l2) >> shift;
      const S v = S(table[k0 + bx * k1 + bxy * k2]);
      // Outside: the border bound (distance to the region in voxels, times h) or "collision".
      out[i] = inside ? v : bound_outside ? (u - c).norm() * h + border : kOutsideDistance<S>;
    }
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
  [[nodiscard]] const std::vector<float>& values() const { return values_; }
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

  // Block (bx, by, bz) covers base samples i0 in [B b, B b + B - 1] per axis; their stencils
  // read samples up to B b + B, clipped to the grid.
  void build_block_minima() {
    const GridDims& n = geometry_.dims();
    const Index B = block_;
    for (int a = 0; a < 3; ++a) block_dims_(a) = (n(a) - 2) / B + 1;  // base samples 0..n-2
    block_min_.assign(static_cast<std::size_t>(block_dims_.prod()), 0.0f);
    for (Index bz = 0; bz < block_dims_(2); ++bz)
      for (Index by = 0; by < block_dims_(1); ++by)
        for (Index bx = 0; bx < block_dims_(0); ++bx) {
          float m = std::numeric_limits<float>::infinity();
          const Index z1 = std::min(n(2) - 1, B * bz + B), y1 = std::min(n(1) - 1, B * by + B);
          const Index x1 = std::min(n(0) - 1, B * bx + B);
          for (Index k = B * bz; k <= z1; ++k)
            for (Index j = B * by; j <= y1; ++j) {
              const float* row = values_.data() + geometry_.index(0, j, k);
              for (Index i = B * bx; i <= x1; ++i) m = std::min(m, row[i]);
            }
          block_min_[static_cast<std::size_t>(bx + block_dims_(0) * (by + block_dims_(1) * bz))] = m;
        }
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
  std::vector<float> values_;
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
