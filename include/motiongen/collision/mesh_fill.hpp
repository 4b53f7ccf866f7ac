// Triangle meshes as obstacles of voxel fields: conservative rasterization
// into an OccupancyGrid (as a surface or as a solid) and an exact, brute-force signed distance
// for tests and exact checks. Issue 5 ("Distance fields", meshes); thesis ch. 4.4.1 (the
// environment SDF at 1 cm); collision-notes.md sec. 2.3 (thin obstacles must not vanish).
//
// Surface. A voxel is marked when the exact distance from its centre to a triangle is
// <= sqrt(3)/2 h, the rule OccupancyGrid::add applies to primitives (voxel_grid.hpp): every voxel
// a triangle touches is marked, so sheets thinner than a voxel never vanish. Each triangle visits
// only the voxel columns over its footprint along its dominant normal axis, at most 4 voxels a
// column, so the cost is O(touched voxels), not O(bounding box).
//
// Solid. The surface, plus every voxel whose centre lies inside. Inside is a winding number
// along voxel rows parallel to the grid's x axis: each triangle adds a signed crossing to the
// rows its yz-projection covers, and a centre is inside when the crossings beyond it sum to a
// non-zero value (so overlapping closed shells fill their union). Rows through vertices and
// edges are resolved by simulation of simplicity: a row is treated as shifted by (eps, eps^2) in
// (y, z), and every edge function is evaluated in one canonical vertex order, so an edge shared
// by two triangles counts for exactly one of them. A row whose crossings do not sum to zero
// (round-off on near-degenerate input) falls back to the generalized winding number per voxel.
// Cost: O(triangles x touched voxels + covered rows + voxels). Filling a solid needs a closed
// mesh (mesh_solid.hpp: every undirected edge shared by exactly two faces that traverse it in
// opposite directions; the first bad edge is reported).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motiongen/collision/mesh_solid.hpp"
#include "motiongen/collision/voxel_grid.hpp"
#include "motiongen/kinematics/mesh.hpp"

namespace motiongen::collision {

enum class MeshFill {
  kSolid,    // closed mesh: the voxels it touches and the voxels inside it
  kSurface,  // any triangle set: only the voxels the triangles touch
};

/// What add_mesh did: the RasterStats of primitives, plus the row crossings of a solid fill and
/// the rows that needed the winding-number fallback (0 on well-formed meshes).
struct MeshRasterStats : RasterStats {
  Index crossings = 0;
  Index fallback_rows = 0;
};

/// Marks the voxels of `grid` that the mesh touches (kSurface), and those inside it (kSolid, which
/// needs a closed mesh). `mesh_O` is in the object frame O, posed in the world by `X_W_O`.
/// `touches_border` as for primitives: the mesh reaches the outer voxel layer.
template <class S>
MeshRasterStats add_mesh(OccupancyGrid<S>& grid, const kinematics::TriangleMesh<S>& mesh_O,
                         const Pose<S>& X_W_O, MeshFill fill, std::string_view mesh_name = "mesh");

/// Closest point of triangle (a, b, c) to p (also for degenerate triangles).
template <class S>
[[nodiscard]] Vector3<S> closest_point_on_triangle(const Vector3<S>& p, const Vector3<S>& a,
                                                   const Vector3<S>& b, const Vector3<S>& c);

/// Exact signed distance of a closed mesh (brute force over all faces per query: for tests,
/// references and exact checks, not for the planner's hot loop). Negative inside, by the
/// winding number (MeshContainment); the gradient is the unit vector from the nearest surface point
/// (the nearest face's normal on the surface).
template <class S = double>
class MeshSdf : public FieldQueries<MeshSdf<S>, S> {
 public:
  using Scalar = S;
  static constexpr const char* kName = "MeshSdf";

  MeshSdf(const kinematics::TriangleMesh<S>& mesh_O, const Pose<S>& X_W_O,
          std::string_view mesh_name = "mesh")
      : vertices_(posed_vertices(mesh_O, X_W_O, mesh_name)), faces_(mesh_O.faces), inside_(vertices_, faces_) {
    for (Index v = 0; v < vertices_.cols(); ++v) bounds_.extend(Vector3<S>(vertices_.col(v)));
  }

  [[nodiscard]] AlignedBox3<S> bounds() const { return bounds_; }

  /// Unchecked evaluation (the caller validated p_W).
  S eval(const Vector3<S>& p_W, Vector3<S>* grad_W) const {
    S best = std::numeric_limits<S>::infinity();
    Vector3<S> best_q = p_W;
    Index best_f = 0;
    for (Index f = 0; f < faces_.cols(); ++f) {
      const Vector3<S> q =
          closest_point_on_triangle<S>(p_W, vertices_.col(faces_(0, f)),
                                       vertices_.col(faces_(1, f)), vertices_.col(faces_(2, f)));
      const S d2 = (p_W - q).squaredNorm();
      if (d2 < best) {
        best = d2;
        best_q = q;
        best_f = f;
      }
    }
    const S sign = inside_.contains(p_W) ? S(-1) : S(1);
    const S d = std::sqrt(best);
    if (grad_W != nullptr) {
      if (d > S(0)) {
        *grad_W = sign * (p_W - best_q) / d;
      } else {  // on the surface: the face normal (outward for a counter-clockwise face)
        const Vector3<S> a = vertices_.col(faces_(0, best_f));
        const Vector3<S> n =
            (vertices_.col(faces_(1, best_f)) - a).cross(vertices_.col(faces_(2, best_f)) - a);
        *grad_W = n.norm() > S(0) ? Vector3<S>(n.normalized()) : Vector3<S>::UnitZ();
      }
    }
    return sign * d;
  }

 private:
  static Matrix3X<S> posed_vertices(const kinematics::TriangleMesh<S>& mesh_O, const Pose<S>& X_W_O,
                                    std::string_view mesh_name) {
    check_closed_mesh(mesh_O, mesh_name);
    const std::string pose_what = std::string(mesh_name) + ": pose X_W_O";
    detail::check_pose(X_W_O, pose_what.c_str());
    Matrix3X<S> V(3, mesh_O.vertices.cols());
    for (Index v = 0; v < V.cols(); ++v) V.col(v) = X_W_O * mesh_O.vertices.col(v);
    return V;
  }

  Matrix3X<S> vertices_;  // world frame
  Eigen::Matrix<int, 3, Eigen::Dynamic> faces_;
  MeshContainment<S> inside_;  // the one containment rule
  AlignedBox3<S> bounds_;
};

static_assert(SignedDistanceField<MeshSdf<double>>);
static_assert(SignedDistanceField<MeshSdf<float>>);

// ---- implementation ---------------------------------------------------------------------------

namespace detail {

/// One side of an edge of a projected triangle (simulation of simplicity, see the header).
template <class S>
struct EdgeSide {
  S value;   // edge function at the row's centre (y, z); 0 when the centre is on the edge
  int side;  // +-1 after the (eps, eps^2) shift; 0 only for an edge that projects to a point
};

/// Edge function of edge i -> j of the yz-projection at (ty, tz), evaluated in the canonical
/// order (lower vertex index first) and negated for the other direction, so that the two faces
/// of a shared edge see exactly opposite values.
template <class S>
EdgeSide<S> edge_side(const Matrix3X<S>& U, int i, int j, S ty, S tz) {
  const bool flip = i > j;
  if (flip) std::swap(i, j);
  const S py = U(1, i), pz = U(2, i);
  const S dy = U(1, j) - py, dz = U(2, j) - pz;
  S value = dy * (tz - pz) - dz * (ty - py);
  int side = value > S(0) ? 1 : value < S(0) ? -1 : 0;
  // On the edge: the shift (eps, eps^2) changes the value by -dz eps + dy eps^2.
  if (side == 0) side = dz != S(0) ? (dz < S(0) ? 1 : -1) : (dy > S(0) ? 1 : dy < S(0) ? -1 : 0);
  if (flip) {
    value = -value;
    side = -side;
  }
  return {value, side};
}

/// floor / ceil of a voxel coordinate, clamped to [-1, n] before the cast (no overflow).
template <class S>
Index floor_index(S x, Index n) {
  return static_cast<Index>(std::floor(std::clamp(x, S(-1), S(n))));
}
template <class S>
Index ceil_index(S x, Index n) {
  return static_cast<Index>(std::ceil(std::clamp(x, S(-1), S(n))));
}

/// The extent [lo, hi] of coordinate v over the part of a planar triangle, vertices (pu, pv),
/// whose u lies in [u_lo, u_hi]; false when that part is empty. The part is convex, so its
/// extremes are triangle vertices inside the slab or edge crossings of the slab's two sides.
/// This keeps the candidate voxels of a sliver triangle near the sliver, not its bounding box.
template <class S>
bool slab_extent(const std::array<S, 3>& pu, const std::array<S, 3>& pv, S u_lo, S u_hi, S& lo,
                 S& hi) {
  lo = std::numeric_limits<S>::infinity();
  hi = -lo;
  auto take = [&](S v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (int i = 0; i < 3; ++i) {
    if (pu[i] >= u_lo && pu[i] <= u_hi) take(pv[i]);
    const int j = (i + 1) % 3;
    const S du = pu[j] - pu[i];
    if (du == S(0)) continue;
    for (const S side : {u_lo, u_hi}) {
      const S t = (side - pu[i]) / du;
      if (t >= S(0) && t <= S(1)) take(pv[i] + t * (pv[j] - pv[i]));
    }
  }
  return lo <= hi;
}

template <class S>
void mark_voxel(OccupancyGrid<S>& grid, Index i, Index j, Index k, RasterStats& stats) {
  if (!grid.occupied(i, j, k)) {
    grid.set_occupied(i, j, k);
    ++stats.marked;
  }
  const GridDims& n = grid.geometry().dims();
  if (i == 0 || j == 0 || k == 0 || i == n(0) - 1 || j == n(1) - 1 || k == n(2) - 1)
    stats.touches_border = true;
}

/// Conservative surface marking; U holds the vertices in voxel units of the grid frame (voxel
/// (i, j, k) has its centre at (i, j, k) + 1/2).
template <class S>
void mark_surface(OccupancyGrid<S>& grid, const Matrix3X<S>& U,
                  const Eigen::Matrix<int, 3, Eigen::Dynamic>& faces, RasterStats& stats) {
  const GridDims& n = grid.geometry().dims();
  const S reach = S(0.8660254037844386);  // sqrt(3)/2 voxel: circumscribed radius of a voxel
  const S reach2 = S(0.75);
  const S slack = S(1e-4);  // widens the candidate ranges; the exact distance decides
  for (Index f = 0; f < faces.cols(); ++f) {
    const Vector3<S> a = U.col(faces(0, f)), b = U.col(faces(1, f)), c = U.col(faces(2, f));
    Eigen::Array<Index, 3, 1> lo, hi;
    bool empty = false;
    for (int ax = 0; ax < 3; ++ax) {
      const S t_lo = std::min({a(ax), b(ax), c(ax)}) - reach - S(0.5) - slack;
      const S t_hi = std::max({a(ax), b(ax), c(ax)}) + reach - S(0.5) + slack;
      lo(ax) = std::max<Index>(0, ceil_index(t_lo, n(ax)));
      hi(ax) = std::min<Index>(n(ax) - 1, floor_index(t_hi, n(ax)));
      empty = empty || lo(ax) > hi(ax);
    }
    if (empty) continue;
    const Vector3<S> nrm = (b - a).cross(c - a);
    int w = 0;
    nrm.cwiseAbs().maxCoeff(&w);
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    // A degenerate face has no plane: its whole box is the candidate set (rare, small).
    const bool flat = !(std::abs(nrm(w)) >
                        S(1e-12) * std::max(S(1), (b - a).squaredNorm() + (c - a).squaredNorm()));
    const S half = flat ? S(0) : reach * nrm.norm() / std::abs(nrm(w)) + slack;
    const std::array<S, 3> pu = {a(u), b(u), c(u)}, pv = {a(v), b(v), c(v)};
    Eigen::Array<Index, 3, 1> ijk;
    for (ijk(u) = lo(u); ijk(u) <= hi(u); ++ijk(u)) {
      // A centre within `reach` of the triangle projects within `reach` of its projection.
      Index v_lo = lo(v), v_hi = hi(v);
      if (!flat) {
        const S cu = S(ijk(u)) + S(0.5);
        S e_lo, e_hi;
        if (!slab_extent(pu, pv, cu - reach - slack, cu + reach + slack, e_lo, e_hi)) continue;
        v_lo = std::max(v_lo, ceil_index(e_lo - reach - slack - S(0.5), n(v)));
        v_hi = std::min(v_hi, floor_index(e_hi + reach + slack - S(0.5), n(v)));
      }
      for (ijk(v) = v_lo; ijk(v) <= v_hi; ++ijk(v)) {
        Index k_lo = lo(w), k_hi = hi(w);
        if (!flat) {
          // Centres within `reach` of the triangle lie within `reach` of its plane: a short run
          // of at most 4 voxels along the dominant axis w.
          const S cu = S(ijk(u)) + S(0.5), cv = S(ijk(v)) + S(0.5);
          const S cw = a(w) - (nrm(u) * (cu - a(u)) + nrm(v) * (cv - a(v))) / nrm(w);
          k_lo = std::max(k_lo, ceil_index(cw - half - S(0.5), n(w)));
          k_hi = std::min(k_hi, floor_index(cw + half - S(0.5), n(w)));
        }
        for (ijk(w) = k_lo; ijk(w) <= k_hi; ++ijk(w)) {
          const Vector3<S> centre = ijk.template cast<S>().matrix() + Vector3<S>::Constant(S(0.5));
          if ((centre - closest_point_on_triangle<S>(centre, a, b, c)).squaredNorm() <= reach2)
            mark_voxel(grid, ijk(0), ijk(1), ijk(2), stats);
        }
      }
    }
  }
}

template <class S>
struct RowCrossing {
  Index row;  // j + ny k
  S x;        // where the row meets the face, in voxel units
  int sign;   // sign of the face normal's x component
};

/// Marks the voxels whose centre lies inside (see the header).
template <class S>
void fill_interior(OccupancyGrid<S>& grid, const Matrix3X<S>& U,
                   const Eigen::Matrix<int, 3, Eigen::Dynamic>& faces, MeshRasterStats& stats) {
  const GridDims& n = grid.geometry().dims();
  const S slack = S(1e-4);  // widens the candidate rows; the exact edge tests decide
  std::vector<RowCrossing<S>> crossings;
  for (Index f = 0; f < faces.cols(); ++f) {
    const int ia = faces(0, f), ib = faces(1, f), ic = faces(2, f);
    const std::array<S, 3> py = {U(1, ia), U(1, ib), U(1, ic)}, pz = {U(2, ia), U(2, ib), U(2, ic)};
    const Index k_lo =
        std::max<Index>(0, ceil_index(std::min({pz[0], pz[1], pz[2]}) - S(0.5) - slack, n(2)));
    const Index k_hi = std::min<Index>(
        n(2) - 1, floor_index(std::max({pz[0], pz[1], pz[2]}) - S(0.5) + slack, n(2)));
    for (Index k = k_lo; k <= k_hi; ++k) {
      // The rows of this layer that can meet the face: its slice at z = k + 1/2.
      S y_lo, y_hi;
      if (!slab_extent(pz, py, S(k) + S(0.5) - slack, S(k) + S(0.5) + slack, y_lo, y_hi)) continue;
      const Index j_lo = std::max<Index>(0, ceil_index(y_lo - S(0.5) - slack, n(1)));
      const Index j_hi = std::min<Index>(n(1) - 1, floor_index(y_hi - S(0.5) + slack, n(1)));
      for (Index j = j_lo; j <= j_hi; ++j) {
        const S ty = S(j) + S(0.5), tz = S(k) + S(0.5);
        // Edge functions opposite each vertex: the unnormalized barycentric coordinates.
        const EdgeSide<S> ea = edge_side(U, ib, ic, ty, tz);
        const EdgeSide<S> eb = edge_side(U, ic, ia, ty, tz);
        const EdgeSide<S> ec = edge_side(U, ia, ib, ty, tz);
        if (ea.side == 0 || ea.side != eb.side || eb.side != ec.side) continue;
        const S sum = ea.value + eb.value + ec.value;  // twice the projected signed area
        if (!(sum * S(ea.side) > S(0))) continue;      // degenerate projection
        const S x = (ea.value * U(0, ia) + eb.value * U(0, ib) + ec.value * U(0, ic)) / sum;
        crossings.push_back({j + n(1) * k, x, ea.side});
      }
    }
  }
  stats.crossings = static_cast<Index>(crossings.size());
  std::sort(crossings.begin(), crossings.end(),
            [](const RowCrossing<S>& l, const RowCrossing<S>& r) {
              return l.row != r.row ? l.row < r.row : l.x < r.x;
            });
  for (std::size_t first = 0; first < crossings.size();) {
    std::size_t last = first;
    int total = 0;
    while (last < crossings.size() && crossings[last].row == crossings[first].row)
      total += crossings[last++].sign;
    const Index j = crossings[first].row % n(1), k = crossings[first].row / n(1);
    if (total != 0) {
      // Inconsistent row (round-off): decide each voxel by the exact winding number.
      ++stats.fallback_rows;
      for (Index i = 0; i < n(0); ++i)
        if (std::abs(winding_number<S>(
                U, faces, Vector3<S>(S(i) + S(0.5), S(j) + S(0.5), S(k) + S(0.5)))) > S(0.5))
          mark_voxel(grid, i, j, k, stats);
    } else {
      // Winding number of the centres between crossings m and m + 1: minus the prefix sum.
      int prefix = 0;
      for (std::size_t m = first; m + 1 < last; ++m) {
        prefix += crossings[m].sign;
        if (prefix == 0) continue;
        // Centres i + 1/2 strictly between the two crossings (a centre on the surface is
        // marked by the surface pass anyway).
        const Index i_lo = std::max<Index>(0, floor_index(crossings[m].x - S(0.5), n(0)) + 1);
        const Index i_hi =
            std::min<Index>(n(0) - 1, ceil_index(crossings[m + 1].x - S(0.5), n(0)) - 1);
        for (Index i = i_lo; i <= i_hi; ++i) mark_voxel(grid, i, j, k, stats);
      }
    }
    first = last;
  }
}

}  // namespace detail

template <class S>
MeshRasterStats add_mesh(OccupancyGrid<S>& grid, const kinematics::TriangleMesh<S>& mesh_O,
                         const Pose<S>& X_W_O, MeshFill fill, std::string_view mesh_name) {
  check_mesh(mesh_O, mesh_name);
  const std::string pose_what = std::string(mesh_name) + ": pose X_W_O";
  detail::check_pose(X_W_O, pose_what.c_str());
  if (fill == MeshFill::kSolid) check_closed_mesh(mesh_O, mesh_name);
  // Vertices in voxel units of the grid frame: u = (X_G_O v - min_G) / h.
  const GridGeometry<S>& geometry = grid.geometry();
  const Pose<S> X_G_O = geometry.inverse_pose() * X_W_O;
  const S inv_h = S(1) / geometry.resolution();
  Matrix3X<S> U(3, mesh_O.vertices.cols());
  for (Index v = 0; v < U.cols(); ++v)
    U.col(v) = (X_G_O * mesh_O.vertices.col(v) - geometry.min_G()) * inv_h;
  MeshRasterStats stats;
  detail::mark_surface(grid, U, mesh_O.faces, stats);
  if (fill == MeshFill::kSolid) detail::fill_interior(grid, U, mesh_O.faces, stats);
  return stats;
}

template <class S>
Vector3<S> closest_point_on_triangle(const Vector3<S>& p, const Vector3<S>& a, const Vector3<S>& b,
                                     const Vector3<S>& c) {
  // Classify p by the triangle's Voronoi regions: three vertices, three edges, the face.
  const Vector3<S> ab = b - a, ac = c - a, ap = p - a;
  if (ab.cross(ac).squaredNorm() <= S(0)) {
    // Degenerate (collinear or coincident vertices): the nearest of the three segments.
    auto on_segment = [&](const Vector3<S>& s, const Vector3<S>& e) -> Vector3<S> {
      const Vector3<S> d = e - s;
      const S l2 = d.squaredNorm();
      return l2 > S(0) ? Vector3<S>(s + std::clamp((p - s).dot(d) / l2, S(0), S(1)) * d) : s;
    };
    Vector3<S> best = on_segment(a, b);
    for (const Vector3<S>& q : {on_segment(b, c), on_segment(c, a)})
      if ((p - q).squaredNorm() < (p - best).squaredNorm()) best = q;
    return best;
  }
  const S d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= S(0) && d2 <= S(0)) return a;
  const Vector3<S> bp = p - b;
  const S d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= S(0) && d4 <= d3) return b;
  const S vc = d1 * d4 - d3 * d2;
  if (vc <= S(0) && d1 >= S(0) && d3 <= S(0)) return a + (d1 / (d1 - d3)) * ab;
  const Vector3<S> cp = p - c;
  const S d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= S(0) && d5 <= d6) return c;
  const S vb = d5 * d2 - d1 * d6;
  if (vb <= S(0) && d2 >= S(0) && d6 <= S(0)) return a + (d2 / (d2 - d6)) * ac;
  const S va = d3 * d6 - d5 * d4;
  if (va <= S(0) && d4 - d3 >= S(0) && d5 - d6 >= S(0))
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const S inv = S(1) / (va + vb + vc);
  return a + ab * (vb * inv) + ac * (vc * inv);
}

}  // namespace motiongen::collision
