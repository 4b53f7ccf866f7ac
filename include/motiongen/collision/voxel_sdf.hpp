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
// Values are stored as float (4 bytes a voxel; 6 M voxels for a 2 x 2 x 1.5 m scene at 1 cm take
// 24 MB); float holds them to < 0.2 um over a few metres. Queries compute in S.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/voxel_grid.hpp"

namespace motiongen::collision {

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
    const Vector3<S> u = (geometry_.inverse_pose() * p_W - c000_G_) * inv_h_;
    const GridDims& n = geometry_.dims();
    Eigen::Array<Index, 3, 1> i0;
    Vector3<S> f;
    bool held[3];
    for (int a = 0; a < 3; ++a) {
      const S top = S(n(a) - 1);
      // The region is u in [-1/2, n - 1/2]; the negated test also catches NaN.
      if (!(u(a) >= S(-0.5) && u(a) <= top + S(0.5))) {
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

  GridGeometry<S> geometry_;
  std::vector<float> values_;
  Vector3<S> c000_G_;
  S inv_h_ = S(1);
};

static_assert(SignedDistanceField<VoxelSdf<double>>);
static_assert(SignedDistanceField<VoxelSdf<float>>);

}  // namespace motiongen::collision
