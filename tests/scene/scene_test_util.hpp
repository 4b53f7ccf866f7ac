// Helpers of the scene tests: small closed meshes built in code, an ASCII STL writer, a per-test
// scratch folder and grid comparisons.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/core/rng.hpp"

namespace motiongen::collision::test {

using Eigen::Vector3d;
using Mesh = kinematics::TriangleMesh<double>;

inline Mesh make_mesh(const std::vector<Vector3d>& vertices,
                      const std::vector<std::array<int, 3>>& faces) {
  Mesh m;
  m.vertices.resize(3, static_cast<Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    m.vertices.col(static_cast<Index>(i)) = vertices[i];
  m.faces.resize(3, static_cast<Index>(faces.size()));
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c)
      m.faces(c, static_cast<Index>(f)) = faces[f][static_cast<std::size_t>(c)];
  return m;
}

/// The first `n` faces of `m` (a mesh with some faces removed). Not conservativeResize: GCC 12
/// reports a false use-after-free inside Eigen's realloc path.
inline Mesh first_faces(const Mesh& m, Index n) {
  Mesh r;
  r.vertices = m.vertices;
  r.faces = m.faces.leftCols(n);
  return r;
}

/// `m` with one more vertex and one more face.
inline Mesh with_extra_face(const Mesh& m, const Vector3d& vertex, const Eigen::Vector3i& face) {
  Mesh r;
  r.vertices.resize(3, m.vertices.cols() + 1);
  r.vertices << m.vertices, vertex;
  r.faces.resize(3, m.faces.cols() + 1);
  r.faces << m.faces, face;
  return r;
}

/// Turns every face of a convex mesh around `inside` counter-clockwise seen from outside.
inline void orient_outward(Mesh& m, const Vector3d& inside) {
  for (Index f = 0; f < m.faces.cols(); ++f) {
    const Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)),
                   c = m.vertices.col(m.faces(2, f));
    if ((b - a).cross(c - a).dot((a + b + c) / 3 - inside) < 0)
      std::swap(m.faces(1, f), m.faces(2, f));
  }
}

/// Box of full sides `size` centred at the origin: 8 vertices, 12 faces.
inline Mesh box_mesh(const Vector3d& size) {
  std::vector<Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                   (i & 4 ? 0.5 : -0.5) * size.z());
  // Each side as a cyclic quad (a, b, c, d) -> (a, b, c), (a, c, d).
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  std::vector<std::array<int, 3>> f;
  for (const auto& q : quads) {
    f.push_back({q[0], q[1], q[2]});
    f.push_back({q[0], q[2], q[3]});
  }
  Mesh m = make_mesh(v, f);
  orient_outward(m, Vector3d::Zero());
  return m;
}

/// Regular icosahedron with circumradius `radius`, centred at the origin.
inline Mesh icosahedron(double radius) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vector3d> v;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0}) {
      v.emplace_back(0, s1, s2 * phi);
      v.emplace_back(s1, s2 * phi, 0);
      v.emplace_back(s2 * phi, 0, s1);
    }
  // Faces: the triples of vertices at mutual distance 2 (the edge length before scaling).
  std::vector<std::array<int, 3>> f;
  auto edge = [&](int i, int j) { return std::abs((v[i] - v[j]).norm() - 2.0) < 1e-9; };
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j)
      for (int k = j + 1; k < 12; ++k)
        if (edge(i, j) && edge(j, k) && edge(i, k)) f.push_back({i, j, k});
  for (auto& p : v) p *= radius / std::sqrt(1 + phi * phi);
  Mesh m = make_mesh(v, f);
  orient_outward(m, Vector3d::Zero());
  return m;
}

/// Octahedron with vertices at +-r on each axis around `centre`.
inline Mesh octahedron(double r, const Vector3d& centre = Vector3d::Zero()) {
  std::vector<Vector3d> v;
  for (int a = 0; a < 3; ++a)
    for (double s : {-1.0, 1.0}) v.push_back(centre + s * r * Vector3d::Unit(a));
  std::vector<std::array<int, 3>> f;
  for (int x : {0, 1})
    for (int y : {2, 3})
      for (int z : {4, 5}) f.push_back({x, y, z});
  Mesh m = make_mesh(v, f);
  orient_outward(m, centre);
  return m;
}

/// Tetrahedron on four given points.
inline Mesh tetrahedron(const Vector3d& a, const Vector3d& b, const Vector3d& c,
                        const Vector3d& d) {
  Mesh m = make_mesh({a, b, c, d}, {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}});
  orient_outward(m, (a + b + c + d) / 4);
  return m;
}

/// Writes `m` as an ASCII STL file (one facet per face, vertices repeated as STL does).
inline void write_ascii_stl(const std::filesystem::path& path, const Mesh& m) {
  std::ofstream out(path);
  out.precision(17);
  out << "solid test\n";
  for (Index f = 0; f < m.faces.cols(); ++f) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const Vector3d p = m.vertices.col(m.faces(c, f));
      out << "vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid test\n";
}

/// A scratch folder unique to the running test and process, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("motiongen_scene_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline Matrix3<double> random_rotation(Rng& rng) {
  Eigen::Vector4d q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
}

/// The voxel of a grid that contains a world point (the point must be inside the region).
inline Eigen::Array<Index, 3, 1> voxel_of(const GridGeometry<double>& g, const Vector3d& p_W) {
  const Vector3d u = (g.inverse_pose() * p_W - g.min_G()) / g.resolution();
  Eigen::Array<Index, 3, 1> ijk;
  for (int a = 0; a < 3; ++a)
    ijk(a) = std::clamp<Index>(static_cast<Index>(std::floor(u(a))), 0, g.dims()(a) - 1);
  return ijk;
}

}  // namespace motiongen::collision::test
