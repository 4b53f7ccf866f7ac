// Triangle meshes as solids: the one rule for "closed" (every undirected edge shared by exactly two
// faces that traverse it in opposite directions) and the one rule for "inside" (a non-zero
// winding number), used by the voxel fill and MeshSdf (mesh_fill.hpp), the scene reader
// (scene_file.hpp) and the exact validator (fcl_scene.hpp). Needs Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "motiongen/collision/sdf.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"
#include "motiongen/kinematics/mesh.hpp"

namespace motiongen::collision {

/// Result of the closedness check. When `closed` is false, the first bad edge (the one whose
/// lowest-numbered face is lowest) is described by its vertices, faces and `problem`.
struct MeshClosedness {
  bool closed = true;
  Index edges = 0;                   // undirected edges
  int vertex_a = -1, vertex_b = -1;  // the bad edge, vertex_a < vertex_b
  int face = -1;                     // the bad edge's lowest face
  int other_face = -1;               // "orientation": the face that traverses it the same way
  int uses = 0;                      // faces that use the edge
  const char* problem = "";          // "boundary", "non-manifold" or "orientation"

  [[nodiscard]] std::string describe() const {
    if (closed) return "closed";
    const std::string edge =
        motiongen::detail::concat("edge (", vertex_a, ", ", vertex_b, ") of face ", face);
    if (std::string_view(problem) == "boundary")
      return edge + " is used by 1 face only (the mesh has a hole)";
    if (std::string_view(problem) == "non-manifold")
      return motiongen::detail::concat(edge, " is used by ", uses, " faces (non-manifold)");
    return motiongen::detail::concat(edge, " is traversed in the same direction by face ",
                                     other_face, " (inconsistent orientation: a face is flipped)");
  }
};

/// Checks indices and finiteness; throws an Error naming `mesh_name` on bad input.
template <class S>
void check_mesh(const kinematics::TriangleMesh<S>& mesh, std::string_view mesh_name);

/// Closedness: every undirected edge shared by exactly two faces with opposite orientation.
template <class S>
[[nodiscard]] MeshClosedness mesh_closedness(const kinematics::TriangleMesh<S>& mesh,
                                             std::string_view mesh_name = "mesh");

/// Throws an Error naming the mesh and its first bad edge unless it is closed.
template <class S>
void check_closed_mesh(const kinematics::TriangleMesh<S>& mesh,
                       std::string_view mesh_name = "mesh");

/// Generalized winding number of a point (sum of the faces' solid angles / 4 pi): +-1 inside a
/// closed mesh (sign by orientation), 0 outside. Exact, O(faces).
template <class S>
[[nodiscard]] S winding_number(const Matrix3X<S>& vertices,
                               const Eigen::Matrix<int, 3, Eigen::Dynamic>& faces,
                               const Vector3<S>& p);

/// Point containment for closed meshes, the one rule of the planner's fields and the exact
/// validator (fcl_scene.hpp): a point is inside when the mesh's winding number around it is not
/// zero, so overlapping closed shells contain their union (an even-odd parity rule would call
/// their overlap outside). The winding number is counted exactly as signed crossings of the ray
/// from the point along +z (faces whose projection turns counter-clockwise count +1, the others
/// -1), with the point perturbed by (eps, eps^2) in (x, y) and each projected edge evaluated in
/// one canonical vertex order, so a ray through a shared edge or vertex counts once per sheet
/// (the same simulation of simplicity as the solid fill's rows). O(faces) with a per-face xy-box
/// test; built once per mesh, in the frame of the points it is asked about.
template <class S = double>
class MeshContainment {
 public:
  MeshContainment(const Matrix3X<S>& vertices, const Eigen::Matrix<int, 3, Eigen::Dynamic>& faces)
      : v_(vertices), f_(faces), xy_box_(4, faces.cols()) {
    for (Index t = 0; t < f_.cols(); ++t) {
      const Vector3<S> a = v_.col(f_(0, t)), b = v_.col(f_(1, t)), c = v_.col(f_(2, t));
      xy_box_.col(t) << std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}),
          std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()});
      box_.extend(a);
      box_.extend(b);
      box_.extend(c);
    }
  }

  /// The winding number of the mesh around p (+1 inside an outward-oriented closed mesh, 2 in
  /// the overlap of two, 0 outside).
  [[nodiscard]] int winding(const Vector3<S>& p) const {
    if (!box_.contains(p)) return 0;
    int sum = 0;
    for (Index t = 0; t < f_.cols(); ++t) {
      // Inclusive: a point on the box's edge may still be inside after the perturbation.
      if (p.x() < xy_box_(0, t) || p.x() > xy_box_(1, t) || p.y() < xy_box_(2, t) || p.y() > xy_box_(3, t)) continue;
      const int i0 = f_(0, t), i1 = f_(1, t), i2 = f_(2, t);
      const S e0 = side(i1, i2, p), e1 = side(i2, i0, p), e2 = side(i0, i1, p);
      const int turn = (e0 > 0 && e1 > 0 && e2 > 0) ? 1 : (e0 < 0 && e1 < 0 && e2 < 0) ? -1 : 0;
      if (turn == 0) continue;
      // Height of the triangle's plane above p (a vertical triangle has no interior in projection).
      const Vector3<S> a = v_.col(i0);
      const Vector3<S> n = (v_.col(i1) - a).cross(v_.col(i2) - a);
      if (n.z() == 0) continue;
      const S z = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z();
      if (z > p.z()) sum += turn;
    }
    return sum;
  }
  [[nodiscard]] bool contains(const Vector3<S>& p) const { return winding(p) != 0; }

 private:
  // Side of p relative to the projected edge ia -> ib; 0 only if the edge projects to a point.
  [[nodiscard]] S side(int ia, int ib, const Vector3<S>& p) const {
    S sign = 1;
    if (ia > ib) {
      std::swap(ia, ib);
      sign = -1;
    }
    const S ax = v_(0, ia), ay = v_(1, ia), dx = v_(0, ib) - ax, dy = v_(1, ib) - ay;
    S w = dx * (p.y() - ay) - dy * (p.x() - ax);
    if (w == 0) w = dy != 0 ? -dy : dx;  // the sign of the eps term, else of the eps^2 term
    return sign * w;
  }

  Matrix3X<S> v_;
  Eigen::Matrix<int, 3, Eigen::Dynamic> f_;
  Eigen::Matrix<S, 4, Eigen::Dynamic> xy_box_;  // per face: min x, max x, min y, max y
  AlignedBox3<S> box_;
};

// ---- implementation ---------------------------------------------------------------------------

template <class S>
void check_mesh(const kinematics::TriangleMesh<S>& mesh, std::string_view mesh_name) {
  check(mesh.faces.cols() > 0 && mesh.vertices.cols() >= 3, mesh_name, ": the mesh is empty (",
        mesh.vertices.cols(), " vertices, ", mesh.faces.cols(), " faces)");
  check_finite(mesh.vertices, mesh_name, ": vertices");
  const Index nv = mesh.vertices.cols();
  for (Index f = 0; f < mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.faces(c, f);
      check(v >= 0 && v < nv, mesh_name, ": face ", f, " refers to vertex ", v,
            ", but the mesh has ", nv, " vertices");
      check(v != mesh.faces((c + 1) % 3, f), mesh_name, ": face ", f, " uses vertex ", v,
            " twice (degenerate face)");
    }
}

template <class S>
MeshClosedness mesh_closedness(const kinematics::TriangleMesh<S>& mesh,
                               std::string_view mesh_name) {
  check_mesh(mesh, mesh_name);
  struct HalfEdge {
    int lo, hi, face;
    bool forward;  // the face traverses lo -> hi
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * static_cast<std::size_t>(mesh.faces.cols()));
  for (Index f = 0; f < mesh.faces.cols(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.faces(c, f), b = mesh.faces((c + 1) % 3, f);
      half_edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), a < b});
    }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& l, const HalfEdge& r) {
    return l.lo != r.lo ? l.lo < r.lo : l.hi != r.hi ? l.hi < r.hi : l.face < r.face;
  });
  MeshClosedness result;
  for (std::size_t first = 0; first < half_edges.size();) {
    std::size_t last = first;
    while (last < half_edges.size() && half_edges[last].lo == half_edges[first].lo &&
           half_edges[last].hi == half_edges[first].hi)
      ++last;
    ++result.edges;
    const int uses = static_cast<int>(last - first);
    const HalfEdge& e = half_edges[first];  // the group's lowest face
    const char* problem = uses == 1 ? "boundary" : uses > 2 ? "non-manifold" : "";
    if (uses == 2 && half_edges[first + 1].forward == e.forward) problem = "orientation";
    if (*problem != '\0' && (result.closed || e.face < result.face)) {
      result.closed = false;
      result.vertex_a = e.lo;
      result.vertex_b = e.hi;
      result.face = e.face;
      result.other_face = uses == 2 ? half_edges[first + 1].face : -1;
      result.uses = uses;
      result.problem = problem;
    }
    first = last;
  }
  return result;
}

template <class S>
void check_closed_mesh(const kinematics::TriangleMesh<S>& mesh, std::string_view mesh_name) {
  const MeshClosedness c = mesh_closedness(mesh, mesh_name);
  check(c.closed, mesh_name, " is not a closed mesh: ", c.describe(),
        "; a solid needs every edge shared by exactly two faces of opposite orientation (fill it "
        "as a surface "
        "instead, or close it)");
}

template <class S>
S winding_number(const Matrix3X<S>& vertices, const Eigen::Matrix<int, 3, Eigen::Dynamic>& faces,
                 const Vector3<S>& p) {
  // Van Oosterom & Strackee (1983): tan(omega / 2) of the solid angle a triangle subtends at p.
  S sum = 0;
  for (Index f = 0; f < faces.cols(); ++f) {
    const Vector3<S> a = vertices.col(faces(0, f)) - p, b = vertices.col(faces(1, f)) - p,
                     c = vertices.col(faces(2, f)) - p;
    const S la = a.norm(), lb = b.norm(), lc = c.norm();
    const S num = a.dot(b.cross(c));
    const S den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    sum += S(2) * std::atan2(num, den);
  }
  return sum / (S(4) * std::numbers::pi_v<S>);
}

}  // namespace motiongen::collision
