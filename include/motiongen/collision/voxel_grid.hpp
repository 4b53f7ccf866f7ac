// Posed voxel grids and occupancy rasterization.
//
// A grid covers an axis-aligned region [min_G, max_G] of its own frame G, posed in the world by
// X_W_G (an object's field lives in the object frame; queries come in world coordinates). Voxel
// (i, j, k) is the cube [min_G + (i, j, k) h, min_G + (i + 1, j + 1, k + 1) h]; its centre is
// min_G + (i + 1/2, j + 1/2, k + 1/2) h. The region is rounded UP to whole voxels: dims =
// ceil((max_G - min_G) / h), min_G kept, so the grid covers at least what was asked.
//
// Rasterization is CONSERVATIVE: every voxel an obstacle touches is marked, so obstacles thinner
// than a voxel do not vanish (collision-notes.md sec. 2.3). A voxel is marked when the obstacle's
// distance at its centre is <= sqrt(3)/2 h, the radius of the voxel's circumscribed sphere: a
// touched voxel always passes, and the test can over-mark by at most (sqrt(3) - 1)/2 h ~ 0.37 h
// beyond the touching voxels, which only moves the field to the safe side.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/edt.hpp"

namespace motiongen::collision {

/// What the user asks for: the region in the grid frame, its pose and the voxel size.
template <class S = double>
struct GridSpec {
  Pose<S> X_W_G = Pose<S>::identity();
  Vector3<S> min_G = Vector3<S>::Zero();
  Vector3<S> max_G = Vector3<S>::Ones();
  S resolution = S(0.01);  // voxel side h in metres (thesis: 1 cm for scenes)
};

/// The validated geometry of a grid: pose, origin, voxel size, counts and index maps.
template <class S = double>
class GridGeometry {
 public:
  /// Largest number of voxels a grid may have (4 bytes each in a field, plus build scratch).
  static constexpr Index kMaxVoxels = Index(1) << 30;

  explicit GridGeometry(const GridSpec<S>& spec) : X_W_G_(spec.X_W_G), min_G_(spec.min_G), h_(spec.resolution) {
    detail::check_pose(spec.X_W_G, "GridSpec: X_W_G");
    check_finite(spec.min_G, "GridSpec: min_G");
    check_finite(spec.max_G, "GridSpec: max_G");
    check_positive(spec.resolution, "GridSpec: resolution");
    double voxels = 1;
    for (int a = 0; a < 3; ++a) {
      const S extent = spec.max_G(a) - spec.min_G(a);
      check(extent > S(0), "GridSpec: max_G must exceed min_G on every axis; axis ", a, " has min ",
            static_cast<double>(spec.min_G(a)), ", max ", static_cast<double>(spec.max_G(a)));
      // A tiny tolerance so that an extent of exactly k voxels gives k, not k + 1, voxels.
      const double n = std::ceil(static_cast<double>(extent / h_) - 1e-6);
      voxels *= std::max(n, 2.0);
      check(voxels <= double(kMaxVoxels), "GridSpec: too many voxels (more than ", kMaxVoxels,
            ") at resolution ", static_cast<double>(h_));
      dims_(a) = std::max<Index>(static_cast<Index>(n), 2);  // trilinear lookup needs 2 samples
    }
    X_G_W_ = X_W_G_.inverse();
  }

  [[nodiscard]] const Pose<S>& pose() const { return X_W_G_; }
  [[nodiscard]] const Pose<S>& inverse_pose() const { return X_G_W_; }
  [[nodiscard]] const Vector3<S>& min_G() const { return min_G_; }
  [[nodiscard]] Vector3<S> max_G() const { return min_G_ + h_ * dims_.template cast<S>().matrix(); }
  [[nodiscard]] S resolution() const { return h_; }
  [[nodiscard]] const GridDims& dims() const { return dims_; }
  [[nodiscard]] Index voxel_count() const { return dims_.prod(); }
  [[nodiscard]] Index index(Index i, Index j, Index k) const { return i + dims_(0) * (j + dims_(1) * k); }
  [[nodiscard]] Vector3<S> centre_G(Index i, Index j, Index k) const {
    return min_G_ + h_ * Vector3<S>(S(i) + S(0.5), S(j) + S(0.5), S(k) + S(0.5));
  }
  [[nodiscard]] Vector3<S> centre_W(Index i, Index j, Index k) const { return X_W_G_ * centre_G(i, j, k); }
  /// World-frame AABB of the grid's region.
  [[nodiscard]] AlignedBox3<S> bounds() const {
    const Vector3<S> half = S(0.5) * h_ * dims_.template cast<S>().matrix();
    return detail::transformed_box<S>(X_W_G_, min_G_ + half, half);
  }
  /// True when the world point lies in the region (faces included).
  [[nodiscard]] bool contains(const Vector3<S>& p_W) const {
    const Vector3<S> u = (X_G_W_ * p_W - min_G_) / h_;
    for (int a = 0; a < 3; ++a)
      if (!(u(a) >= S(0) && u(a) <= S(dims_(a)))) return false;
    return true;
  }

 private:
  Pose<S> X_W_G_, X_G_W_;
  Vector3<S> min_G_;
  S h_;
  GridDims dims_;
};

/// What one rasterization call did. `touches_border` says that the obstacle reaches the outer
/// layer of voxels: the grid border may cut it (a scene builder fails on this unless the cut is
/// intended). `outside_points` counts points of a point set that fell outside the region (they
/// are not marked; nothing is dropped silently).
struct RasterStats {
  Index marked = 0;  // voxels newly marked
  bool touches_border = false;
  Index outside_points = 0;
};

/// Occupancy of a posed grid, filled from analytic obstacles and point sets.
template <class S = double>
class OccupancyGrid {
 public:
  using Scalar = S;

  explicit OccupancyGrid(const GridSpec<S>& spec)
      : geometry_(spec), occupied_(static_cast<std::size_t>(geometry_.voxel_count()), 0) {}

  [[nodiscard]] const GridGeometry<S>& geometry() const { return geometry_; }
  [[nodiscard]] const std::vector<std::uint8_t>& occupancy() const { return occupied_; }
  [[nodiscard]] bool occupied(Index i, Index j, Index k) const { return occupied_[flat(i, j, k)] != 0; }
  void set_occupied(Index i, Index j, Index k, bool value = true) { occupied_[flat(i, j, k)] = value ? 1 : 0; }
  [[nodiscard]] Index occupied_count() const {
    Index n = 0;
    for (auto o : occupied_) n += o != 0;
    return n;
  }

  /// Marks every voxel that `shape` touches (conservative, see the header). `shape` is any field
  /// whose distance never over-estimates the true distance to the obstacle (the analytic
  /// primitives and their unions) and whose bounds() contain the obstacle.
  template <SignedDistanceField F>
    requires std::same_as<typename F::Scalar, S>
  RasterStats add(const F& shape) {
    RasterStats stats;
    const AlignedBox3<S> box_W = shape.bounds();
    if (box_W.isEmpty()) return stats;
    const S h = geometry_.resolution();
    const S reach = S(0.8660254037844386) * h;  // sqrt(3)/2 h: circumscribed radius of a voxel
    // Range of voxels whose circumscribed sphere can meet the shape's box (in the grid frame).
    const AlignedBox3<S> box_G = detail::transformed_box<S>(geometry_.inverse_pose(), box_W.center(), box_W.sizes() / S(2));
    const GridDims& n = geometry_.dims();
    Eigen::Array<Index, 3, 1> lo, hi;
    for (int a = 0; a < 3; ++a) {
      const S u_lo = (box_G.min()(a) - reach - geometry_.min_G()(a)) / h;
      const S u_hi = (box_G.max()(a) + reach - geometry_.min_G()(a)) / h;
      lo(a) = std::max<Index>(0, static_cast<Index>(std::floor(u_lo)));
      hi(a) = std::min<Index>(n(a) - 1, static_cast<Index>(std::floor(u_hi)));
      if (u_hi < S(0) || lo(a) > hi(a)) return stats;  // entirely outside the grid
    }
    for (Index k = lo(2); k <= hi(2); ++k)
      for (Index j = lo(1); j <= hi(1); ++j)
        for (Index i = lo(0); i <= hi(0); ++i) {
          if (shape.distance(geometry_.centre_W(i, j, k)) > reach) continue;
          auto& cell = occupied_[flat(i, j, k)];
          if (cell == 0) {
            cell = 1;
            ++stats.marked;
          }
          if (i == 0 || j == 0 || k == 0 || i == n(0) - 1 || j == n(1) - 1 || k == n(2) - 1)
            stats.touches_border = true;
        }
    return stats;
  }

  /// Marks the voxel that contains each world point (a point on a face goes to the upper voxel;
  /// on the region's max face, to the last one). Points outside the region are counted.
  RasterStats add_points(const Eigen::Ref<const Matrix3X<S>>& P_W) {
    check_finite(P_W, "OccupancyGrid::add_points: points P_W");
    RasterStats stats;
    const GridDims& n = geometry_.dims();
    for (Index c = 0; c < P_W.cols(); ++c) {
      const Vector3<S> u = (geometry_.inverse_pose() * P_W.col(c) - geometry_.min_G()) / geometry_.resolution();
      Eigen::Array<Index, 3, 1> ijk;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        if (!(u(a) >= S(0) && u(a) <= S(n(a)))) inside = false;
        ijk(a) = std::min<Index>(n(a) - 1, static_cast<Index>(std::floor(std::max(u(a), S(0)))));
      }
      if (!inside) {
        ++stats.outside_points;
        continue;
      }
      auto& cell = occupied_[flat(ijk(0), ijk(1), ijk(2))];
      if (cell == 0) {
        cell = 1;
        ++stats.marked;
      }
      if ((ijk == 0).any() || (ijk == n - 1).any()) stats.touches_border = true;
    }
    return stats;
  }

 private:
  std::size_t flat(Index i, Index j, Index k) const {
    const GridDims& n = geometry_.dims();
    check(i >= 0 && j >= 0 && k >= 0 && i < n(0) && j < n(1) && k < n(2), "OccupancyGrid: voxel (", i, ", ", j,
          ", ", k, ") outside dims (", n(0), ", ", n(1), ", ", n(2), ")");
    return static_cast<std::size_t>(geometry_.index(i, j, k));
  }

  GridGeometry<S> geometry_;
  std::vector<std::uint8_t> occupied_;
};

}  // namespace motiongen::collision
