// The fibre models of the paper's figure 6 (fiber_branch "layout": "through" with a junction ball, fiber_pair
// "arrangement": "adjacent"): closed surfaces with the volume of an independently computed union, one fibre
// lying on the other without touching, and the same Y seen from above (rasterised silhouettes of the meshes'
// triangles against each other and against the analytic outline).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "render/base/error.h"
#include "render/base/rng.h"
#include "sampling/geometry.h"
#include "tests/sampling/mesh_test_support.h"

using namespace fluorosim;

namespace {
constexpr double kPi = 3.14159265358979323846;

Mesh fromJson(const std::string& text) { return test::geometryFromJson(text); }

std::string errorOf(const std::string& text) {
  try {
    fromJson(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Distance from p to the segment ab, written out here (not the code under test's segmentDistance).
double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  double ab[3], ap[3], l2 = 0, t = 0;
  for (int k = 0; k < 3; ++k) ab[k] = b[k] - a[k], ap[k] = p[k] - a[k], l2 += ab[k] * ab[k], t += ap[k] * ab[k];
  t = l2 > 0 ? std::clamp(t / l2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
  return std::sqrt(d2);
}

// The paper's Y at radius r, arm length len, branch angle a (degrees), junction ball rj: inside?
struct Y {
  double r, len, a, rj;
  Vec3 arm() const { return {len * std::cos(a * kPi / 180), len * std::sin(a * kPi / 180), 0}; }
  bool inside(const Vec3& p) const {
    return distanceToSegment(p, {-len, 0, 0}, {len, 0, 0}) < r || distanceToSegment(p, {0, 0, 0}, arm()) < r ||
           std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) < rj;
  }
  // Seen from above: the same, in the plane z = 0.
  bool footprint(double x, double y) const { return inside({x, y, 0}); }
};

// Monte Carlo volume of a region in a box (n points, fixed seed).
template <typename F>
double monteCarloVolume(F inside, const Vec3& lo, const Vec3& hi, int n) {
  Rng rng(23, 0, 0);
  int in = 0;
  for (int i = 0; i < n; ++i) {
    Vec3 p{lo[0] + (hi[0] - lo[0]) * rng.uniform(), lo[1] + (hi[1] - lo[1]) * rng.uniform(),
           lo[2] + (hi[2] - lo[2]) * rng.uniform()};
    in += inside(p);
  }
  return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) * in / n;
}

// The silhouette seen from above: grid cell (i, j) of side cell from lo is set when its centre lies in the xy
// projection of a triangle (edge-function test of every triangle).
struct Silhouette {
  double x0, y0, cell;
  int nx, ny;
  std::vector<char> in;
  Silhouette(double x0_, double y0_, double cell_, int nx_, int ny_)
      : x0(x0_), y0(y0_), cell(cell_), nx(nx_), ny(ny_), in(static_cast<size_t>(nx_) * ny_, 0) {}
  double x(int i) const { return x0 + (i + 0.5) * cell; }
  double y(int j) const { return y0 + (j + 0.5) * cell; }
  void rasterise(const Mesh& m) {
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      if (area == 0) continue;
      int i0 = std::max(0, static_cast<int>((std::min({a[0], b[0], c[0]}) - x0) / cell) - 1);
      int i1 = std::min(nx - 1, static_cast<int>((std::max({a[0], b[0], c[0]}) - x0) / cell) + 1);
      int j0 = std::max(0, static_cast<int>((std::min({a[1], b[1], c[1]}) - y0) / cell) - 1);
      int j1 = std::min(ny - 1, static_cast<int>((std::max({a[1], b[1], c[1]}) - y0) / cell) + 1);
      auto edge = [](const Vec3& p, const Vec3& q, double px, double py) {
        return (q[0] - p[0]) * (py - p[1]) - (q[1] - p[1]) * (px - p[0]);
      };
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          double s = area > 0 ? 1 : -1, e0 = s * edge(a, b, x(i), y(j)), e1 = s * edge(b, c, x(i), y(j)),
                 e2 = s * edge(c, a, x(i), y(j));
          if (e0 >= 0 && e1 >= 0 && e2 >= 0) in[static_cast<size_t>(j) * nx + i] = 1;
        }
    }
  }
  double area() const { return cell * cell * std::count(in.begin(), in.end(), 1); }
  // Area set in exactly one of the two.
  double differenceArea(const Silhouette& o) const {
    size_t n = 0;
    for (size_t k = 0; k < in.size(); ++k) n += in[k] != o.in[k];
    return cell * cell * n;
  }
};

Silhouette silhouetteOf(const Mesh& m) {
  Silhouette s(-2.5, -0.8, 0.01, 460, 260);
  s.rasterise(m);
  return s;
}

Silhouette silhouetteOf(const Y& y) {
  Silhouette s(-2.5, -0.8, 0.01, 460, 260);
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) s.in[static_cast<size_t>(j) * s.nx + i] = y.footprint(s.x(i), s.y(j));
  return s;
}

const char* kBranch =
    R"({"type": "fiber_branch", "layout": "through", "radius_um": 0.2, "length_um": 2, "angle_deg": 40, "resolution": 24)";
const char* kAdjacent =
    R"({"type": "fiber_pair", "arrangement": "adjacent", "radius_um": 0.2, "length_um": 2, "angle_deg": 40, "resolution": 32})";
}  // namespace

TEST_CASE("fiber_branch through layout: one closed surface with the union's volume, thickened by the junction ball",
          "[sampling]") {
  for (double rj : {0.2, 0.4}) {
    INFO("junction radius " << rj);
    std::string text = std::string(kBranch) + (rj > 0.2 ? R"(, "junction_radius_um": 0.4})" : "}");
    Mesh m = fromJson(text);
    EdgeReport e = analyzeEdges(m);
    CHECK(e.watertight());
    // One connected surface of a sphere's topology: V - E + F = 2.
    CHECK(static_cast<long>(m.vertices.size()) - static_cast<long>(e.edges) + static_cast<long>(m.triangles.size()) ==
          2);
    Y y{0.2, 2, 40, rj};
    double mc = monteCarloVolume([&](const Vec3& p) { return y.inside(p); }, {-2.45, -0.45, -0.45}, {2.25, 1.55, 0.45},
                                 400000);                   // 1 sigma about 0.3%
    CHECK(enclosedVolume(m) == Approx(mc).epsilon(0.035));  // marching tetrahedra cuts corners by 1-3%
    // A point in the ball beside the junction, outside every fibre: inside only with the ball.
    CHECK(windingNumber(m, {-0.1, -0.3, 0}) == Approx(rj > 0.2 ? 1.0 : 0.0).margin(1e-6));
  }
  // The ball adds about its volume outside the fibres (Monte Carlo): 4/3 π (0.4³) less what the fibres hold.
  Y thin{0.2, 2, 40, 0.2}, thick{0.2, 2, 40, 0.4};
  double added = monteCarloVolume([&](const Vec3& p) { return thick.inside(p) && !thin.inside(p); }, {-0.4, -0.4, -0.4},
                                  {0.4, 0.4, 0.4}, 200000);
  double grown = enclosedVolume(fromJson(std::string(kBranch) + R"(, "junction_radius_um": 0.4})")) -
                 enclosedVolume(fromJson(std::string(kBranch) + "}"));
  CHECK(added > 0.05);  // well above the marching tetrahedra's error on the whole Y (about 0.01 µm³)
  CHECK(grown == Approx(added).epsilon(0.05));
}

TEST_CASE("fiber_pair adjacent: a fibre along x and one lying on it from the junction, closed and apart",
          "[sampling]") {
  Mesh m = fromJson(kAdjacent);
  EdgeReport e = analyzeEdges(m);
  CHECK(e.watertight());
  // Capsules: π r² L + 4/3 π r³ each; the lower one has centre line 2 × length_um, the upper one length_um.
  auto capsule = [](double r, double len) { return kPi * r * r * len + 4.0 / 3 * kPi * r * r * r; };
  CHECK(enclosedVolume(m) == Approx(capsule(0.2, 4) + capsule(0.2, 2)).epsilon(8e-3));
  auto b = bounds(m);
  CHECK(b[0][0] == Approx(-2.2).epsilon(1e-6));
  CHECK(b[0][2] == Approx(-0.2).epsilon(1e-6));
  CHECK(b[1][2] == Approx(3.02 * 0.2).epsilon(1e-6));  // the upper axis one diameter (+2% gap) above the lower
  // Over the junction: in the lower fibre, in the gap between the two (outside), in the upper one.
  CHECK(windingNumber(m, {0, 0, 0.19}) == Approx(1.0).margin(1e-6));
  CHECK(windingNumber(m, {0, 0, 0.202}) == Approx(0.0).margin(1e-6));
  CHECK(windingNumber(m, {0.1 * std::cos(kPi * 40 / 180), 0.1 * std::sin(kPi * 40 / 180), 0.25}) ==
        Approx(1.0).margin(1e-6));
  // Far along the arm the upper fibre stays one diameter up: inside at z = 0.404, outside at z = 0.
  CHECK(windingNumber(m, {1.5 * std::cos(kPi * 40 / 180), 1.5 * std::sin(kPi * 40 / 180), 0.404}) ==
        Approx(1.0).margin(1e-6));
  CHECK(windingNumber(m, {1.5 * std::cos(kPi * 40 / 180), 1.5 * std::sin(kPi * 40 / 180), 0}) ==
        Approx(0.0).margin(1e-6));
}

TEST_CASE("Seen from above the branching and the adjacent fibres are the same Y, the crossing pair is not",
          "[sampling]") {
  Silhouette branch = silhouetteOf(fromJson(std::string(kBranch) + "}"));
  Silhouette adjacent = silhouetteOf(fromJson(kAdjacent));
  Silhouette exact = silhouetteOf(Y{0.2, 2, 40, 0.2});
  INFO("areas: branch " << branch.area() << ", adjacent " << adjacent.area() << ", exact " << exact.area());
  // Each within 1% of the analytic outline's area (polygons and the marching grid cut its edges; an arm 1° off
  // would move about 3%), and the two much closer to each other than to an X of the same fibres.
  CHECK(branch.differenceArea(exact) < 0.01 * exact.area());
  CHECK(adjacent.differenceArea(exact) < 0.01 * exact.area());
  CHECK(branch.differenceArea(adjacent) < 0.01 * exact.area());
  Silhouette crossing = silhouetteOf(
      fromJson(R"({"type": "fiber_pair", "radius_um": 0.2, "length_um": 4, "angle_deg": 40, "resolution": 32})"));
  CHECK(crossing.differenceArea(exact) > 0.4 * exact.area());
  // A junction ball of twice the radius shows as a bulge of at most its disc's area beyond the fibres.
  Silhouette ball = silhouetteOf(fromJson(std::string(kBranch) + R"(, "junction_radius_um": 0.4})"));
  Silhouette ballExact = silhouetteOf(Y{0.2, 2, 40, 0.4});
  double bulge = ballExact.differenceArea(exact);
  CHECK(bulge > 0.1);
  CHECK(bulge < kPi * (0.16 - 0.04));
  CHECK(ball.differenceArea(ballExact) < 0.01 * ballExact.area());
  CHECK(ball.differenceArea(adjacent) > 0.7 * bulge);
}

TEST_CASE("Fibre keys: arrangement, layout and junction_radius_um are validated with key paths", "[sampling]") {
  struct Case {
    const char *type, *key, *path, *what;
  };
  for (const Case& c : {Case{"fiber_pair", R"("arrangement": "x")", "specimens[0].geometry.arrangement", "adjacent"},
                        Case{"fiber_branch", R"("layout": 1)", "specimens[0].geometry.layout", "through"},
                        Case{"fiber_branch", R"("junction_radius_um": 0.05)",
                             "specimens[0].geometry.junction_radius_um", "from radius_um"},
                        Case{"fiber_branch", R"("junction_radius_um": 0.5)", "junction_radius_um", "4 × radius_um"},
                        // A pair has no junction ball, a branch no arrangement.
                        Case{"fiber_pair", R"("junction_radius_um": 0.2)", "junction_radius_um", "unknown key"},
                        Case{"fiber_branch", R"("arrangement": "adjacent")", "arrangement", "unknown key"}}) {
    std::string e = errorOf(std::string(R"({"type": ")") + c.type +
                            R"(", "radius_um": 0.1, "length_um": 2, "angle_deg": 40, )" + c.key + "}");
    INFO(c.key << ": " << e);
    CHECK_THAT(e, Catch::Contains(c.path) && Catch::Contains(c.what));
  }
  // The defaults are the old shapes: crossing X, symmetric Y without a ball.
  Mesh x = fromJson(R"({"type": "fiber_pair", "radius_um": 0.2, "length_um": 4, "angle_deg": 60})");
  Mesh xc = fromJson(
      R"({"type": "fiber_pair", "radius_um": 0.2, "length_um": 4, "angle_deg": 60, "arrangement": "crossing"})");
  CHECK(x.vertices == xc.vertices);
  Mesh y = fromJson(R"({"type": "fiber_branch", "radius_um": 0.2, "length_um": 2, "angle_deg": 60})");
  Mesh ys = fromJson(
      R"({"type": "fiber_branch", "radius_um": 0.2, "length_um": 2, "angle_deg": 60, "layout": "symmetric", "junction_radius_um": 0.2})");
  CHECK(y.vertices == ys.vertices);
  CHECK(bounds(y)[0][1] == Approx(-2 * std::sin(kPi / 6) - 0.2).epsilon(0.02));  // symmetric: an arm below y = 0
}
