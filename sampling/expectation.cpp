#include "sampling/expectation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "render/base/error.h"
#include "sampling/vec3_ops.h"

namespace fluorosim {

using namespace v3;

namespace {
void checkSpacing(double spacingUm) {
  if (!(spacingUm > 0) || !std::isfinite(spacingUm)) throw Error("expectation labeling: spacing_um must be > 0");
}

[[noreturn]] void tooMany(double points, double spacingUm) {
  throw Error("expectation labeling: spacing_um " + std::to_string(spacingUm) + " would need over " +
              std::to_string(static_cast<long long>(points)) + " points (limit " +
              std::to_string(kMaxExpectationPoints) + "); use a larger spacing_um");
}

double longestEdge(const Vec3* v, int n) {
  double l = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) l = std::max(l, norm(sub(v[i], v[j])));
  return l;
}

// Per cell (triangle or tetrahedron): m = ceil(longest edge / spacing), so each of its m^(corners-1)
// pieces has edges near spacing or below; points gets the total. Refuses more than the point limit.
template <size_t N>
std::vector<int> subdivisionLevels(const std::vector<Vec3>& verts, const std::vector<std::array<uint32_t, N>>& cells,
                                   double spacing, double& points) {
  checkSpacing(spacing);
  std::vector<int> level(cells.size());
  points = 0;
  for (size_t c = 0; c < cells.size(); ++c) {
    Vec3 v[N];
    for (size_t k = 0; k < N; ++k) v[k] = verts[cells[c][k]];
    double m = std::max(1.0, std::ceil(longestEdge(v, static_cast<int>(N)) / spacing));
    points += std::pow(std::min(m, 1e6), static_cast<double>(N - 1));
    if (points > kMaxExpectationPoints) tooMany(points, spacing);
    level[c] = static_cast<int>(m);
  }
  return level;
}

void pushPoint(Fluorophores& out, const Vec3& p, double weight, int32_t specimen) {
  out.push(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]), static_cast<float>(weight),
           specimen);
}

// Centroids of the edgewise (Kuhn) subdivision of the ordered simplex 1 >= x1 >= x2 >= x3 >= 0 into m³
// equal-volume sub-simplices, as barycentric weights of its corners (0,0,0), (1,0,0), (1,1,0), (1,1,1).
std::vector<std::array<double, 4>> kuhnCentroids(int m) {
  static const int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<std::array<double, 4>> out;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j)
      for (int k = 0; k <= j; ++k)
        for (const auto& p : kPerm) {
          int v[3] = {i, j, k};
          double c[3] = {4.0 * i, 4.0 * j, 4.0 * k};  // 4 × (sum of the sub-simplex's four corners)
          bool inside = true;
          for (int step = 0; step < 3 && inside; ++step) {
            ++v[p[step]];
            inside = v[0] <= m && v[0] >= v[1] && v[1] >= v[2];
            c[p[step]] += 3 - step;
          }
          if (!inside) continue;
          double x1 = c[0] / (4.0 * m), x2 = c[1] / (4.0 * m), x3 = c[2] / (4.0 * m);
          out.push_back({1 - x1, x1 - x2, x2 - x3, x3});
        }
  return out;
}
}  // namespace

Fluorophores expectationSurface(const Mesh& mesh, double density, float brightness, double spacing, int32_t specimen) {
  checkSpacing(spacing);
  Fluorophores out;
  struct Piece {
    Vec3 a, b, c;
  };
  std::vector<Piece> stack;
  const double s2 = spacing * spacing;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!(triangleArea(mesh, t) > 0)) continue;
    const auto& tri = mesh.triangles[t];
    stack.push_back({mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]});
    while (!stack.empty()) {
      Piece p = stack.back();
      stack.pop_back();
      double ab = dot(sub(p.b, p.a), sub(p.b, p.a)), bc = dot(sub(p.c, p.b), sub(p.c, p.b));
      double ca = dot(sub(p.a, p.c), sub(p.a, p.c));
      if (std::max({ab, bc, ca}) <= s2) {
        double area = 0.5 * norm(cross(sub(p.b, p.a), sub(p.c, p.a)));
        pushPoint(out, mul(add(add(p.a, p.b), p.c), 1.0 / 3), density * brightness * area, specimen);
        if (out.size() > kMaxExpectationPoints) tooMany(static_cast<double>(out.size()), spacing);
        continue;
      }
      const double longest = std::max({ab, bc, ca}), shortest = std::min({ab, bc, ca});
      if (longest > 4 * s2 && shortest * 16 < longest) {
        // A sliver (longest-edge bisection would cut it into ever thinner slivers, about (length/spacing)^1.6
        // of them): strips across it, cut parallel to its shortest edge, short enough that a strip's pieces
        // (short edge w, strip length l, diagonal about √(l² + w²)) meet the spacing where w allows; pieces
        // still too long go round again.
        Vec3 A = p.a, B = p.b, C = p.c;  // BC the shortest edge, A its opposite corner
        if (ca == shortest) A = p.b, B = p.c, C = p.a;
        else if (ab == shortest) A = p.c, B = p.a, C = p.b;
        const double w2 = std::min(shortest, 0.81 * s2);
        const int k = static_cast<int>(std::ceil(std::sqrt(longest / (s2 - w2))));
        Vec3 P0 = A, Q0 = A;
        for (int i = 1; i <= k; ++i) {
          const double t = static_cast<double>(i) / k;
          Vec3 P1 = add(A, mul(sub(B, A), t)), Q1 = add(A, mul(sub(C, A), t));
          stack.push_back({P0, P1, Q1});
          if (i > 1) stack.push_back({P0, Q1, Q0});
          P0 = P1;
          Q0 = Q1;
        }
        continue;
      }
      // Halve the longest edge: the two halves keep the piece's third corner.
      if (ab >= bc && ab >= ca) {
        Vec3 m = mul(add(p.a, p.b), 0.5);
        stack.push_back({p.a, m, p.c});
        stack.push_back({m, p.b, p.c});
      } else if (bc >= ca) {
        Vec3 m = mul(add(p.b, p.c), 0.5);
        stack.push_back({p.a, p.b, m});
        stack.push_back({p.a, m, p.c});
      } else {
        Vec3 m = mul(add(p.c, p.a), 0.5);
        stack.push_back({p.a, p.b, m});
        stack.push_back({m, p.b, p.c});
      }
    }
  }
  return out;
}

Fluorophores expectationVolume(const TetMesh& tm, double density, float brightness, double spacing, int32_t specimen) {
  double points = 0;
  std::vector<int> level = subdivisionLevels(tm.vertices, tm.tets, spacing, points);
  Fluorophores out;
  out.reserve(static_cast<size_t>(points));
  std::vector<std::vector<std::array<double, 4>>> centroids;  // by m
  for (size_t t = 0; t < tm.tets.size(); ++t) {
    int m = level[t];
    if (centroids.size() <= static_cast<size_t>(m)) centroids.resize(m + 1);
    if (centroids[m].empty()) centroids[m] = kuhnCentroids(m);
    double w = density * brightness * tetVolume(tm, t) / (static_cast<double>(m) * m * m);
    if (!(w > 0)) continue;
    const auto& q = tm.tets[t];
    const Vec3 &A = tm.vertices[q[0]], &B = tm.vertices[q[1]], &C = tm.vertices[q[2]], &D = tm.vertices[q[3]];
    for (const auto& b : centroids[m]) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = b[0] * A[k] + b[1] * B[k] + b[2] * C[k] + b[3] * D[k];
      pushPoint(out, p, w, specimen);
    }
  }
  return out;
}

}  // namespace fluorosim
