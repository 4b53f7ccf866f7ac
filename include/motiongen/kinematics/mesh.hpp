// Triangle meshes of collision elements: STL reading (binary and ASCII) and URI resolution.
//
// Meshes are read only when geometry is asked for, never at model load. URIs are resolved as
//   package://<pkg>/<rest>  ->  <root>/<pkg>/<rest>, or <root>/<rest> when <root> is named <pkg>,
//                               for the first package root (given at load time) where it exists;
//   file:///abs/path        ->  /abs/path;
//   relative/path           ->  relative to the URDF's folder.
// STL stores each triangle with its own three vertices; identical vertices are merged so that the
// mesh has shared edges (closedness checks and FCL's BVH need them).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/kinematics/model.hpp"

namespace motiongen::kinematics {

template <class S = double>
struct TriangleMesh {
  Matrix3X<S> vertices;                          // 3 x V
  Eigen::Matrix<int, 3, Eigen::Dynamic> faces;   // 3 x F, counter-clockwise seen from outside
};

/// Resolves a mesh URI to a file that exists, or throws naming the URI and every place searched.
inline std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::string& source_directory,
                                              const std::vector<std::string>& package_paths) {
  namespace fs = std::filesystem;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  std::vector<fs::path> candidates;
  if (uri.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const auto slash = rest.find('/');
    check(slash != std::string::npos && slash > 0, "mesh URI '", uri, "' has no package name");
    const std::string pkg = rest.substr(0, slash), tail = rest.substr(slash + 1);
    for (const auto& root : package_paths) {
      candidates.push_back(fs::path(root) / pkg / tail);
      if (fs::path(root).filename() == pkg) candidates.push_back(fs::path(root) / tail);
    }
    if (package_paths.empty())
      fail("mesh URI '", uri, "' needs a package path for package '", pkg, "' (none was given)");
  } else if (uri.rfind(file_prefix, 0) == 0) {
    candidates.push_back(fs::path(uri.substr(file_prefix.size())));
  } else {
    const fs::path p(uri);
    candidates.push_back(p.is_absolute() || source_directory.empty() ? p : fs::path(source_directory) / p);
  }
  std::string searched;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
    searched += (searched.empty() ? "" : ", ") + c.string();
  }
  fail("mesh URI '", uri, "' not found (searched: ", searched, ")");
}

/// Reads a binary or ASCII STL file, merging identical vertices and applying `scale` per axis.
template <class S = double>
TriangleMesh<S> read_stl(const std::filesystem::path& path, const Vector3<S>& scale = Vector3<S>::Ones()) {
  std::ifstream in(path, std::ios::binary);
  check(static_cast<bool>(in), "cannot open STL file '", path.string(), "'");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::array<float, 9>> tris;
  bool binary = false;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50ull * n;
    if (binary) {
      tris.resize(n);
      for (std::uint32_t t = 0; t < n; ++t) std::memcpy(tris[t].data(), bytes.data() + 84 + 50ull * t + 12, 36);
    }
  }
  if (!binary) {
    std::istringstream s(bytes);
    std::string word;
    s >> word;
    check(word == "solid", "STL file '", path.string(),
          "' is neither binary (size does not match its triangle count) nor ASCII (no 'solid')");
    std::array<float, 9> tri{};
    int k = 0;
    while (s >> word) {
      if (word == "vertex") {
        check(k < 3, "STL file '", path.string(), "': facet ", tris.size(), " has more than 3 vertices");
        s >> tri[3 * k] >> tri[3 * k + 1] >> tri[3 * k + 2];
        check(!s.fail(), "STL file '", path.string(), "': bad vertex in facet ", tris.size());
        ++k;
      } else if (word == "endfacet") {
        check(k == 3, "STL file '", path.string(), "': facet ", tris.size(), " has ", k, " vertices");
        tris.push_back(tri);
        k = 0;
      }
    }
  }
  check(!tris.empty(), "STL file '", path.string(), "' has no triangles");
  std::map<std::array<float, 3>, int> index;
  std::vector<std::array<float, 3>> verts;
  TriangleMesh<S> mesh;
  mesh.faces.resize(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const std::array<float, 3> v{tris[t][3 * c], tris[t][3 * c + 1], tris[t][3 * c + 2]};
      for (float x : v) check(std::isfinite(x), "STL file '", path.string(), "': non-finite vertex in facet ", t);
      auto [it, inserted] = index.emplace(v, static_cast<int>(verts.size()));
      if (inserted) verts.push_back(v);
      mesh.faces(c, static_cast<Eigen::Index>(t)) = it->second;
    }
  mesh.vertices.resize(3, static_cast<Eigen::Index>(verts.size()));
  for (std::size_t i = 0; i < verts.size(); ++i)
    for (int c = 0; c < 3; ++c) mesh.vertices(c, static_cast<Eigen::Index>(i)) = S(verts[i][c]) * scale(c);
  return mesh;
}

/// Reads the mesh of collision element `element` of `model` (scaled, in the element's frame).
template <class S>
TriangleMesh<S> load_collision_mesh(const Model<S>& model, const CollisionElement<S>& element) {
  check(element.type == ShapeType::kMesh, "load_collision_mesh: element '", element.name, "' is a ",
        to_string(element.type), ", not a mesh");
  return read_stl<S>(resolve_mesh_uri(element.mesh_uri, model.source_directory(), model.package_paths()), element.size);
}

}  // namespace motiongen::kinematics
