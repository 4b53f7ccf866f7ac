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
// Lower bounds: the field also keeps, per block of kBlock^3 voxels, the minimum of the samples
// that any point in the block interpolates from. A trilinear value is a convex combination of
// its 8 samples, so lower_bound(p) <= distance(p) exactly, from one load of a table small enough
// for the cache (6 M voxels at kBlock = 4 give 94 k floats). The collision report uses it to skip
// the exact query for spheres that cannot be the closest or penetrate.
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

  /// Builds the field of `grid`'s occupancy: two exact EDTs, O(voxels).
  explicit VoxelSdf(const OccupancyGrid<S>& grid)
      : geometry_(grid.geometry()), values_(signed_distance_transform(grid.occupancy(), geometry_.dims())) {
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
  static constexpr Index kBlock = 4;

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
      b[a] = i0 / kBlock;
    }
    return S(block_min_[static_cast<std::size_t>(b[0] + block_dims_(0) * (b[1] + block_dims_(1) * b[2]))]);
  }

  /// A value <= distance(p) for every point p of the ball (c_W, radius): the minimum over the
  /// blocks of the first pyramid level whose blocks are at least the ball's diameter wide (so the
  /// ball meets at most 2 x 2 x 2 of them), read from that level's dilated table in one load.
  /// Outside the region: kOutsideDistance (OutsidePolicy::kCollision) or the border bound
  /// (kLowerBound).
  template <class D>
  [[nodiscard]] S ball_lower_bound(const Eigen::MatrixBase<D>& c_W, S radius) const {
    const Vector3<S> u = to_grid(c_W);
    const S r = radius * inv_h_;
    // Level l has blocks of kBlock * 2^l base samples; pick the first at least 2 r + 1 wide.
    std::size_t level = 0;
    while (level + 1 < pyramid_.size() && S(kBlock << level) < S(2) * r + S(1)) ++level;
    const Index side = kBlock << level;
    const GridDims& dims = pyramid_dims_[level];
    Index lo[3];
    bool clipped = false;
    for (int a = 0; a < 3; ++a) {
      const S u_lo = u(a) - r, u_hi = u(a) + r;
      if (!(u_lo >= S(-0.5) && u_hi <= hi_(a))) clipped = true;
      if (!(u_hi >= S(-0.5) && u_lo <= hi_(a)))  // the whole ball is outside
        return policy_ == OutsidePolicy::kLowerBound ? border_min_ : kOutsideDistance<S>;
      // Base samples of the ball's points: floor(u) clamped to [0, n - 2].
      lo[a] = std::clamp<Index>(static_cast<Index>(std::max(u_lo, S(0))), 0, last_(a)) / side;
    }
    if (clipped && policy_ == OutsidePolicy::kCollision) return kOutsideDistance<S>;
    // The ball spans blocks lo..lo+1 at most on each axis (side >= 2 r + 1): one load of the
    // dilated table, which holds the minimum over those 2 x 2 x 2 blocks.
    const float m = dilated_[level][static_cast<std::size_t>(lo[0] + dims(0) * (lo[1] + dims(1) * lo[2]))];
    return clipped ? std::min(S(m), border_min_) : S(m);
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

  // Block (bx, by, bz) covers base samples i0 in [kBlock b, kBlock b + kBlock - 1] per axis;
  // their stencils read samples up to kBlock b + kBlock, clipped to the grid.
  void build_block_minima() {
    const GridDims& n = geometry_.dims();
    for (int a = 0; a < 3; ++a) block_dims_(a) = (n(a) - 2) / kBlock + 1;  // base samples 0..n-2
    block_min_.assign(static_cast<std::size_t>(block_dims_.prod()), 0.0f);
    for (Index bz = 0; bz < block_dims_(2); ++bz)
      for (Index by = 0; by < block_dims_(1); ++by)
        for (Index bx = 0; bx < block_dims_(0); ++bx) {
          float m = std::numeric_limits<float>::infinity();
          const Index z1 = std::min(n(2) - 1, kBlock * bz + kBlock), y1 = std::min(n(1) - 1, kBlock * by + kBlock);
          const Index x1 = std::min(n(0) - 1, kBlock * bx + kBlock);
          for (Index k = kBlock * bz; k <= z1; ++k)
            for (Index j = kBlock * by; j <= y1; ++j) {
              const float* row = values_.data() + geometry_.index(0, j, k);
              for (Index i = kBlock * bx; i <= x1; ++i) m = std::min(m, row[i]);
            }
          block_min_[static_cast<std::size_t>(bx + block_dims_(0) * (by + block_dims_(1) * bz))] = m;
        }
    // Pyramid: level 0 is the block table, level l + 1 the minimum of 2 x 2 x 2 blocks of level
    // l, up to blocks of 64 base samples (64 cm at 1 cm).
    pyramid_.clear();
    pyramid_dims_.clear();
    pyramid_.push_back(block_min_);
    pyramid_dims_.push_back(block_dims_);
    while ((kBlock << (pyramid_.size() - 1)) < 64) {
      const GridDims& d0 = pyramid_dims_.back();
      const GridDims d1 = (d0 + 1) / 2;
      std::vector<float> next(static_cast<std::size_t>(d1.prod()), std::numeric_limits<float>::infinity());
      const std::vector<float>& prev = pyramid_.back();
      for (Index z = 0; z < d0(2); ++z)
        for (Index y = 0; y < d0(1); ++y)
          for (Index x = 0; x < d0(0); ++x) {
            float& c = next[static_cast<std::size_t>(x / 2 + d1(0) * (y / 2 + d1(1) * (z / 2)))];
            c = std::min(c, prev[static_cast<std::size_t>(x + d0(0) * (y + d0(1) * z))]);
          }
      pyramid_.push_back(std::move(next));
      pyramid_dims_.push_back(d1);
    }
    // Dilated copies: entry b = min over blocks b + {0, 1}^3 (clipped to the table).
    dilated_.clear();
    for (std::size_t l = 0; l < pyramid_.size(); ++l) {
      const GridDims& d = pyramid_dims_[l];
      const std::vector<float>& t = pyramid_[l];
      std::vector<float> out(t.size());
      for (Index z = 0; z < d(2); ++z)
        for (Index y = 0; y < d(1); ++y)
          for (Index x = 0; x < d(0); ++x) {
            float m = std::numeric_limits<float>::infinity();
            for (Index dz = 0; dz < 2 && z + dz < d(2); ++dz)
              for (Index dy = 0; dy < 2 && y + dy < d(1); ++dy)
                for (Index dx = 0; dx < 2 && x + dx < d(0); ++dx)
                  m = std::min(m, t[static_cast<std::size_t>(x + dx + d(0) * (y + dy + d(1) * (z + dz)))]);
            out[static_cast<std::size_t>(x + d(0) * (y + d(1) * z))] = m;
          }
      dilated_.push_back(std::move(out));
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
  std::vector<std::vector<float>> pyramid_;  // block minima at block sides kBlock * 2^l
  std::vector<std::vector<float>> dilated_;  // per level: minima over 2 x 2 x 2 blocks
  std::vector<GridDims> pyramid_dims_;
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
