// Writes wedge.stl: the closed ramp-shaped block of examples/scenes/table.json (ASCII STL, metres).
//
// A triangular prism: the cross-section (x, z) = (-0.10, 0), (0.10, 0), (0.10, 0.10) extruded over
// y in [-0.08, 0.08]; the object frame sits at the centre of its base, z up. 6 vertices, 8
// triangles, each counter-clockwise seen from outside (the order TriangleMesh expects).
// Not built by CMake; regenerate with
//   c++ -std=c++20 -O2 make_wedge_stl.cpp -o /tmp/make_wedge_stl && /tmp/make_wedge_stl wedge.stl
#include <array>
#include <cmath>
#include <cstdio>

namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "wedge.stl";
  constexpr double kHalfX = 0.10, kHalfY = 0.08, kHeight = 0.10;
  // 0-2: the triangle at y = -kHalfY; 3-5: the same at y = +kHalfY.
  const std::array<Vec, 6> v = {{{-kHalfX, -kHalfY, 0},
                                 {kHalfX, -kHalfY, 0},
                                 {kHalfX, -kHalfY, kHeight},
                                 {-kHalfX, kHalfY, 0},
                                 {kHalfX, kHalfY, 0},
                                 {kHalfX, kHalfY, kHeight}}};
  const int faces[8][3] = {{0, 1, 2}, {3, 5, 4},   // side caps (normals -y, +y)
                           {0, 3, 4}, {0, 4, 1},   // base (normal -z)
                           {1, 4, 5}, {1, 5, 2},   // tall back face (normal +x)
                           {0, 2, 5}, {0, 5, 3}};  // slope (normal up and towards -x)
  std::FILE* out = std::fopen(path, "w");
  if (out == nullptr) {
    std::perror(path);
    return 1;
  }
  std::fprintf(out, "solid wedge\n");
  for (const auto& f : faces) {
    Vec n = cross(sub(v[f[1]], v[f[0]]), sub(v[f[2]], v[f[0]]));
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c /= len;
    std::fprintf(out, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n[0], n[1], n[2]);
    for (int c = 0; c < 3; ++c)
      std::fprintf(out, "      vertex %.9g %.9g %.9g\n", v[f[c]][0], v[f[c]][1], v[f[c]][2]);
    std::fprintf(out, "    endloop\n  endfacet\n");
  }
  std::fprintf(out, "endsolid wedge\n");
  return std::fclose(out) == 0 ? 0 : 1;
}
