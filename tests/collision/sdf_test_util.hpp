// Helpers shared by the collision tests: random poses and points, a shelf-like scene.
#pragma once

#include <algorithm>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "motiongen/collision/primitives.hpp"
#include "motiongen/core/rng.hpp"

namespace motiongen::collision::test {

using Eigen::Vector3d;

inline Matrix3<double> random_rotation(Rng& rng) {
  Eigen::Vector4d q;
  rng.fill_normal(q);
  q.normalize();
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
}

inline Pose<double> random_pose(Rng& rng, double spread) {
  Pose<double> X;
  X.R = random_rotation(rng);
  for (int a = 0; a < 3; ++a) X.p(a) = rng.uniform(-spread, spread);
  return X;
}

inline Eigen::Vector3d random_point(Rng& rng, const AlignedBox3<double>& box) {
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a) p(a) = rng.uniform(box.min()(a), box.max()(a));
  return p;
}

/// A shelf-like scene of disjoint primitives in the grid region [-0.5, 0.5] x [-0.4, 0.4] x [0, 0.8]
/// (world frame), with a 4 mm plate thinner than a 1 cm voxel and rotated parts.
inline PrimitiveUnion<double> reference_scene() {
  PrimitiveUnion<double> scene;
  auto rot = [](double angle, Eigen::Vector3d axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  };
  scene.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), {0.0, 0.0, 0.05}}, {0.8, 0.6, 0.04}));
  scene.add(Box<double>(Pose<double>{rot(0.4, {0.2, 1.0, 0.3}), {-0.25, 0.1, 0.3}}, {0.12, 0.2, 0.08}));
  scene.add(Box<double>(Pose<double>{rot(0.1, {1.0, 0.0, 0.0}), {0.2, -0.15, 0.5}}, {0.3, 0.2, 0.004}));
  scene.add(Sphere<double>(Eigen::Vector3d(0.25, 0.2, 0.25), 0.07));
  scene.add(Cylinder<double>(Pose<double>{rot(0.7, {1.0, 0.3, 0.0}), {-0.2, -0.2, 0.55}}, 0.04, 0.2));
  scene.add(Capsule<double>(Pose<double>{rot(1.2, {0.0, 1.0, 0.2}), {0.1, 0.2, 0.62}}, 0.03, 0.15));
  return scene;
}

// Central differences of a field at p with step `step` (fixed-size: gradient_check.hpp's dynamic
// vectors trip GCC 12's AVX-512 false-positive warnings under -march=native).
template <class F>
Vector3d central_differences(const F& field, const Vector3d& p, double step) {
  Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Vector3d pp = p, pm = p;
    pp(a) += step;
    pm(a) -= step;
    g(a) = (field.distance(pp) - field.distance(pm)) / (2 * step);
  }
  return g;
}

// Gradients against central differences at random points away from kinks: a point within ~1e-5
// of a medial surface (or, for grids, of a plane of voxel centres) shows up as a disagreement
// between the fine and the coarse differences and is skipped.
template <class F>
inline void expect_gradients_match(const F& field, Rng& rng, const AlignedBox3<double>& box, int samples) {
  int compared = 0;
  for (int s = 0; s < samples; ++s) {
    const Vector3d p = random_point(rng, box);
    Vector3d g;
    (void)field.distance(p, &g);
    const Vector3d fd = central_differences(field, p, 1e-7), fd_coarse = central_differences(field, p, 1e-5);
    if ((fd - fd_coarse).norm() > 1e-4) continue;
    EXPECT_LT((g - fd).norm() / std::max({g.norm(), fd.norm(), 1e-12}), 1e-6) << "at " << p.transpose();
    ++compared;
  }
  EXPECT_GT(compared, samples * 9 / 10);
}

}  // namespace motiongen::collision::test
