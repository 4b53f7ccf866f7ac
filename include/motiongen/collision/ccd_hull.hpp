// Posed convex hulls with libccd 2.1 (component motiongen::fcl): intersection by GJK or MPR,
// penetration by GJK + EPA or MPR (shared/reference/collision-notes.md sec. 4).
//
// libccd 2.1 has no separation-distance call (only intersection, GJK separation vector and
// penetration); convex distance must come from FCL (GST_INDEP, fcl_scene.hpp) or a GJK of our
// own. Its default iteration cap is unbounded (degenerate input can hang, fcl#578): CcdOptions
// caps it.
//
// Measured per-call times (throwaway program, Release -O3 -march=native, 2-core shared VM;
// re-measure before quoting):
//   libccd box-box, intersecting: GJK 0.50-0.56 us, MPR 0.31-0.51 us, GJK+EPA 1.9-3.3 us,
//     MPR penetration 0.50-0.89 us
//
// libccd's header lives in /usr/include, a system directory: no warnings, no pragmas.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ccd/ccd.h>

#include "motiongen/collision/sdf.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

/// A convex hull given by its vertex set (3 x V, hull frame H; interior points are harmless) and
/// a pose. libccd only needs the support mapping: the furthest vertex in a world direction.
class ConvexHull {
 public:
  explicit ConvexHull(const Eigen::Ref<const Eigen::MatrixXd>& vertices_H,
                      const Pose<double>& X_W_H = Pose<double>::identity()) {
    motiongen::check(vertices_H.rows() == 3 && vertices_H.cols() > 0,
                     "ConvexHull: vertices_H must be 3 x V with V >= 1, got ", vertices_H.rows(),
                     "x", vertices_H.cols());
    check_finite(vertices_H, "ConvexHull: vertices_H");
    vertices_H_ = vertices_H;
    centroid_H_ = vertices_H_.rowwise().mean();
    set_pose(X_W_H);
  }

  void set_pose(const Pose<double>& X_W_H) {
    detail::check_pose(X_W_H, "ConvexHull: pose X_W_H");
    X_W_H_ = X_W_H;
  }
  [[nodiscard]] const Pose<double>& pose() const { return X_W_H_; }
  [[nodiscard]] const Matrix3X<double>& vertices() const { return vertices_H_; }

  /// The vertex furthest along `direction_W`, in world coordinates.
  [[nodiscard]] Vector3<double> support_W(const Vector3<double>& direction_W) const {
    const Vector3<double> d_H = X_W_H_.R.transpose() * direction_W;
    Index best = 0;
    (d_H.transpose() * vertices_H_).maxCoeff(&best);
    return X_W_H_ * vertices_H_.col(best);
  }
  /// The vertex centroid in world coordinates: an interior point, as MPR needs.
  [[nodiscard]] Vector3<double> centre_W() const { return X_W_H_ * centroid_H_; }

 private:
  Matrix3X<double> vertices_H_;
  Vector3<double> centroid_H_;
  Pose<double> X_W_H_;
};

enum class CcdMethod { kGjk, kMpr };  // penetration: kGjk is GJK + EPA

struct CcdOptions {
  // libccd's default is unbounded; degenerate input can then loop forever (fcl#578).
  unsigned long max_iterations = 500;
  double epa_tolerance = 1e-6;  // libccd's default 1e-4 m is coarse for robot parts
  double mpr_tolerance = 1e-6;
};

/// Penetration of b into a: translating b by depth * direction_W brings them to touching contact;
/// point_W is libccd's contact position (world). Zero when not intersecting.
struct HullPenetration {
  bool intersecting = false;
  double depth = 0;
  Vector3<double> direction_W = Vector3<double>::Zero();
  Vector3<double> point_W = Vector3<double>::Zero();
};

namespace detail {

inline void ccd_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Vector3<double> s = static_cast<const ConvexHull*>(obj)->support_W(
      Vector3<double>(dir->v[0], dir->v[1], dir->v[2]));
  ccdVec3Set(out, s.x(), s.y(), s.z());
}

inline void ccd_centre(const void* obj, ccd_vec3_t* out) {
  const Vector3<double> c = static_cast<const ConvexHull*>(obj)->centre_W();
  ccdVec3Set(out, c.x(), c.y(), c.z());
}

inline ccd_t make_ccd(const CcdOptions& options) {
  motiongen::check(options.max_iterations > 0, "CcdOptions: max_iterations must be positive");
  check_positive(options.epa_tolerance, "CcdOptions: epa_tolerance");
  check_positive(options.mpr_tolerance, "CcdOptions: mpr_tolerance");
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd_support;
  ccd.support2 = ccd_support;
  ccd.center1 = ccd_centre;
  ccd.center2 = ccd_centre;
  ccd.max_iterations = options.max_iterations;
  ccd.epa_tolerance = options.epa_tolerance;
  ccd.mpr_tolerance = options.mpr_tolerance;
  return ccd;
}

}  // namespace detail

/// Whether two posed hulls intersect (touching counts), by GJK or MPR.
inline bool hulls_intersect(const ConvexHull& a, const ConvexHull& b,
                            CcdMethod method = CcdMethod::kGjk, const CcdOptions& options = {}) {
  const ccd_t ccd = detail::make_ccd(options);
  return method == CcdMethod::kGjk ? ccdGJKIntersect(&a, &b, &ccd) != 0
                                   : ccdMPRIntersect(&a, &b, &ccd) != 0;
}

/// Penetration depth, direction and point of two posed hulls, by GJK + EPA or by MPR (MPR's depth
/// is an estimate along the centre-to-centre portal, exact only in symmetric cases).
inline HullPenetration hull_penetration(const ConvexHull& a, const ConvexHull& b,
                                        CcdMethod method = CcdMethod::kGjk,
                                        const CcdOptions& options = {}) {
  const ccd_t ccd = detail::make_ccd(options);
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  ccdVec3Set(&dir, 0, 0, 0);
  ccdVec3Set(&pos, 0, 0, 0);
  const int status = method == CcdMethod::kGjk
                         ? ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos)
                         : ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos);
  motiongen::check(status != -2, "hull_penetration: libccd could not allocate its polytope");
  HullPenetration out;
  if (status != 0) return out;
  out.intersecting = true;
  out.depth = depth;
  out.direction_W = Vector3<double>(dir.v[0], dir.v[1], dir.v[2]);
  out.point_W = Vector3<double>(pos.v[0], pos.v[1], pos.v[2]);
  return out;
}

}  // namespace motiongen::collision
