#include "sampling/primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "render/base/limits.h"
#include "sampling/vec3_ops.h"

namespace fluorosim {

using namespace v3;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Refuses a primitive of more triangles than max_triangles before building it (what names the shape).
void checkBuild(const char* what, double triangles) {
  checkTriangles(triangles < 1.8e19 ? static_cast<uint64_t>(triangles) : UINT64_MAX, "", what);
}

// Flips every triangle of a closed mesh whose signed volume is negative.
void orientOutward(Mesh& m) {
  if (enclosedVolume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

// A unit vector perpendicular to d (unit).
Vec3 perpendicular(const Vec3& d) {
  Vec3 axis = std::fabs(d[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(sub(axis, mul(d, dot(axis, d))));
}

// Surface of revolution about the x axis of a profile of (axial, radial) points, traversed clockwise
// in the (axial, radial) plane so that normals face away from the enclosed solid. Points with radius 0
// are single pole vertices. closed joins the last point to the first.
Mesh revolve(const std::vector<std::array<double, 2>>& profile, bool closed, int segments) {
  double triangles = 0;  // per profile edge: 2 per segment, 1 next to a pole, 0 along the axis
  for (size_t k = 0; k + (closed ? 0 : 1) < profile.size(); ++k)
    triangles += segments * ((profile[k][1] != 0) + (profile[(k + 1) % profile.size()][1] != 0));
  checkBuild("surface of revolution", triangles);
  Mesh m;
  std::vector<uint32_t> first(profile.size());
  for (size_t k = 0; k < profile.size(); ++k) {
    first[k] = static_cast<uint32_t>(m.vertices.size());
    double a = profile[k][0], r = profile[k][1];
    if (r == 0) {
      m.vertices.push_back({a, 0, 0});
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      double th = 2 * kPi * j / segments;
      m.vertices.push_back({a, r * std::cos(th), r * std::sin(th)});
    }
  }
  auto vid = [&](size_t k, int j) {
    return profile[k][1] == 0 ? first[k] : first[k] + static_cast<uint32_t>(j % segments);
  };
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a != b && b != c && c != a) m.triangles.push_back({a, b, c});
  };
  size_t edges = closed ? profile.size() : profile.size() - 1;
  for (size_t k = 0; k < edges; ++k) {
    size_t k1 = (k + 1) % profile.size();
    if (profile[k][1] == 0 && profile[k1][1] == 0) continue;
    for (int j = 0; j < segments; ++j) {
      emit(vid(k, j), vid(k1, j + 1), vid(k1, j));
      emit(vid(k, j), vid(k, j + 1), vid(k1, j + 1));
    }
  }
  return m;
}

// Clockwise (axial, radial) profile of a capsule along x with centre line -half..half.
// ringStep > 0: rings along the cylinder at most ringStep apart (the same surface, in short facets: TetGen then
// fills it with short tetrahedra instead of ones as long as the capsule).
std::vector<std::array<double, 2>> capsuleProfile(double half, double r, int segments, double ringStep = 0) {
  int q = std::max(2, segments / 4);
  std::vector<std::array<double, 2>> p;
  for (int i = 0; i <= q; ++i) {  // left hemisphere: pole to equator
    double phi = kPi / 2 * i / q;
    p.push_back({-half - r * std::cos(phi), i == 0 ? 0.0 : r * std::sin(phi)});
  }
  const int rings = ringStep > 0 ? static_cast<int>(std::ceil(2 * half / ringStep)) : 1;
  for (int i = 1; i < rings; ++i) p.push_back({-half + 2 * half * i / rings, r});
  for (int i = 0; i <= q; ++i) {  // right hemisphere: equator to pole
    double phi = kPi / 2 * i / q;
    p.push_back({half + r * std::sin(phi), i == q ? 0.0 : r * std::cos(phi)});
  }
  return p;
}

// Rotates a mesh built along x so that x maps to direction d (unit), then moves it to centre.
void alignX(Mesh& m, const Vec3& d, const Vec3& centre) {
  Vec3 u = perpendicular(d), w = cross(d, u);
  for (auto& v : m.vertices) v = add(centre, add(mul(d, v[0]), add(mul(u, v[1]), mul(w, v[2]))));
}
}  // namespace

Mesh makeEllipsoid(const Vec3& radii, int level) {
  checkBuild("ellipsoid", 20 * std::pow(4.0, level));
  Mesh m = makeIcosphere(1.0, level);
  for (auto& v : m.vertices) v = {v[0] * radii[0], v[1] * radii[1], v[2] * radii[2]};
  return m;
}

Mesh makeBox(const Vec3& size, int n) {
  checkBuild("box", 12.0 * n * n);
  Mesh m;
  // Face with fixed axis a at side s (-1 or +1); (b, c) span it so that b × c = s·e_a (outward).
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      int b = (a + 1) % 3, c = (a + 2) % 3;
      if (s < 0) std::swap(b, c);
      uint32_t base = static_cast<uint32_t>(m.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p{};
          p[a] = 0.5 * s * size[a];
          p[b] = size[b] * (static_cast<double>(i) / n - 0.5);
          p[c] = size[c] * (static_cast<double>(j) / n - 0.5);
          m.vertices.push_back(p);
        }
      auto id = [&](int i, int j) { return base + static_cast<uint32_t>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
          m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
  weldVertices(m);
  return m;
}

Mesh makeTube(double r, double length, double inner, bool capped, int segments) {
  double h = 0.5 * length;
  if (inner > 0) {
    if (capped) return revolve({{-h, inner}, {-h, r}, {h, r}, {h, inner}}, true, segments);
    Mesh m = revolve({{-h, r}, {h, r}}, false, segments);
    appendMesh(m, revolve({{h, inner}, {-h, inner}}, false, segments));
    return m;
  }
  if (capped) return revolve({{-h, 0}, {-h, r}, {h, r}, {h, 0}}, false, segments);
  return revolve({{-h, r}, {h, r}}, false, segments);
}

Mesh makeSweptTube(const std::vector<Vec3>& input, double r, int segments) {
  std::vector<Vec3> p;
  double scale = 0;
  for (const auto& q : input) scale = std::max({scale, std::fabs(q[0]), std::fabs(q[1]), std::fabs(q[2])});
  for (const auto& q : input)
    if (p.empty() || norm(sub(q, p.back())) > 1e-9 * std::max(scale, r)) p.push_back(q);
  if (p.size() < 2) throw std::invalid_argument("the centre line needs at least two distinct points");
  size_t m = p.size();
  checkBuild("swept tube", 2.0 * segments * static_cast<double>(m));  // sides of m - 1 pieces and two caps
  std::vector<Vec3> d(m - 1);
  for (size_t i = 0; i + 1 < m; ++i) d[i] = normalized(sub(p[i + 1], p[i]));
  for (size_t i = 1; i + 1 < m; ++i)
    if (dot(d[i - 1], d[i]) < std::cos(179.0 * kPi / 180.0))
      throw std::invalid_argument("the centre line turns back on itself at point " + std::to_string(i));
  Mesh out;
  Vec3 u = perpendicular(d[0]), v = cross(d[0], u);
  for (size_t i = 0; i < m; ++i) {
    Vec3 din = d[i == 0 ? 0 : i - 1];
    Vec3 plane = (i == 0 || i + 1 == m) ? din : normalized(add(din, d[i]));
    for (int j = 0; j < segments; ++j) {
      double th = 2 * kPi * j / segments;
      Vec3 q = add(mul(u, r * std::cos(th)), mul(v, r * std::sin(th)));
      // Mitre: move along the incoming direction onto the bisecting plane.
      q = sub(q, mul(din, dot(q, plane) / dot(din, plane)));
      out.vertices.push_back(add(p[i], q));
    }
    if (i > 0 && i + 1 < m) {  // parallel-transport the frame to the next segment
      Vec3 k = cross(din, d[i]);
      double s = norm(k), c = dot(din, d[i]);
      if (s > 1e-15) {
        k = mul(k, 1.0 / s);
        u = add(add(mul(u, c), mul(cross(k, u), s)), mul(k, dot(k, u) * (1 - c)));
      }
      u = normalized(sub(u, mul(d[i], dot(u, d[i]))));
      v = cross(d[i], u);
    }
  }
  auto R = [&](size_t i, int j) { return static_cast<uint32_t>(i * segments + (j % segments)); };
  for (size_t i = 0; i + 1 < m; ++i)
    for (int j = 0; j < segments; ++j) {
      out.triangles.push_back({R(i, j), R(i + 1, j + 1), R(i + 1, j)});
      out.triangles.push_back({R(i, j), R(i, j + 1), R(i + 1, j + 1)});
    }
  uint32_t c0 = static_cast<uint32_t>(out.vertices.size());
  out.vertices.push_back(p[0]);
  out.vertices.push_back(p[m - 1]);
  for (int j = 0; j < segments; ++j) {
    out.triangles.push_back({c0, R(0, j + 1), R(0, j)});
    out.triangles.push_back({c0 + 1, R(m - 1, j), R(m - 1, j + 1)});
  }
  orientOutward(out);
  return out;
}

std::vector<Vec3> catmullRomSpline(const std::vector<Vec3>& input, int samplesPerSpan) {
  std::vector<Vec3> pts;
  for (const auto& q : input)
    if (pts.empty() || norm(sub(q, pts.back())) > 0) pts.push_back(q);
  if (pts.size() < 3) return pts;
  size_t n = pts.size();
  auto at = [&](long i) {
    if (i < 0) return sub(mul(pts[0], 2), pts[1]);
    if (i >= static_cast<long>(n)) return sub(mul(pts[n - 1], 2), pts[n - 2]);
    return pts[static_cast<size_t>(i)];
  };
  auto lerp = [](const Vec3& a, const Vec3& b, double ta, double tb, double t) {
    return add(mul(a, (tb - t) / (tb - ta)), mul(b, (t - ta) / (tb - ta)));
  };
  std::vector<Vec3> out;
  for (size_t s = 0; s + 1 < n; ++s) {
    Vec3 p0 = at(static_cast<long>(s) - 1), p1 = at(s), p2 = at(s + 1), p3 = at(s + 2);
    double t0 = 0, t1 = t0 + std::sqrt(norm(sub(p1, p0))), t2 = t1 + std::sqrt(norm(sub(p2, p1))),
           t3 = t2 + std::sqrt(norm(sub(p3, p2)));
    for (int k = 0; k < samplesPerSpan; ++k) {
      double t = t1 + (t2 - t1) * k / samplesPerSpan;
      Vec3 a1 = lerp(p0, p1, t0, t1, t), a2 = lerp(p1, p2, t1, t2, t), a3 = lerp(p2, p3, t2, t3, t);
      Vec3 b1 = lerp(a1, a2, t0, t2, t), b2 = lerp(a2, a3, t1, t3, t);
      out.push_back(lerp(b1, b2, t1, t2, t));
    }
  }
  out.push_back(pts.back());
  return out;
}

std::vector<Vec3> helixCentreline(double R, double pitch, double turns, int perTurn) {
  int n = std::max(2, static_cast<int>(std::ceil(turns * perTurn)));
  double height = pitch * turns;
  std::vector<Vec3> out;
  for (int i = 0; i <= n; ++i) {
    double t = turns * i / n;  // in turns
    out.push_back({R * std::cos(2 * kPi * t), R * std::sin(2 * kPi * t), pitch * t - 0.5 * height});
  }
  return out;
}

Mesh makeTorus(double R, double r, int segments) {
  // Minor circle, clockwise in the (axial, radial) plane; revolved about x, then x -> z.
  std::vector<std::array<double, 2>> prof;
  for (int j = 0; j < segments; ++j) {
    double phi = 2 * kPi * j / segments;
    prof.push_back({r * std::cos(phi), R - r * std::sin(phi)});
  }
  int major = std::clamp(static_cast<int>(std::ceil(segments * R / r)), segments, 8 * segments);
  Mesh m = revolve(prof, true, major);
  for (auto& v : m.vertices) v = {v[1], v[2], v[0]};  // cyclic permutation: a rotation
  orientOutward(m);
  return m;
}

Mesh makeCapsule(const Vec3& a, const Vec3& b, double r, int segments, double ringStep) {
  Vec3 ab = sub(b, a);
  double len = norm(ab);
  Mesh m = revolve(capsuleProfile(0.5 * len, r, segments, ringStep), false, segments);
  alignX(m, len > 0 ? mul(ab, 1.0 / len) : Vec3{1, 0, 0}, mul(add(a, b), 0.5));
  return m;
}

Mesh makeFiberPair(double r, double length, double angleDeg, int segments, FiberArrangement arrangement) {
  const double h = 0.5 * angleDeg * kPi / 180.0, ring = 2 * kPi * r / segments;  // about square facets
  if (arrangement == FiberArrangement::Adjacent) {
    double a = 2 * h, z = 2.02 * r;
    Mesh m = makeCapsule({-length, 0, 0}, {length, 0, 0}, r, segments, ring);
    appendMesh(m, makeCapsule({0, 0, z}, {length * std::cos(a), length * std::sin(a), z}, r, segments, ring));
    return m;
  }
  double z = 1.01 * r;
  Vec3 d1{std::cos(h), std::sin(h), 0}, d2{std::cos(h), -std::sin(h), 0};
  Mesh m =
      makeCapsule(add(mul(d1, -0.5 * length), {0, 0, -z}), add(mul(d1, 0.5 * length), {0, 0, -z}), r, segments, ring);
  appendMesh(
      m, makeCapsule(add(mul(d2, -0.5 * length), {0, 0, z}), add(mul(d2, 0.5 * length), {0, 0, z}), r, segments, ring));
  return m;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  Vec3 ab = sub(b, a), ap = sub(p, a);
  double l2 = dot(ab, ab), t = l2 > 0 ? std::clamp(dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
  return norm(sub(ap, mul(ab, t)));
}

std::vector<std::array<Vec3, 2>> fiberBranchSegments(double length, double angleDeg, BranchLayout layout) {
  const Vec3 o{0, 0, 0};
  const double a = angleDeg * kPi / 180.0;
  if (layout == BranchLayout::Through)
    return {
        {Vec3{-length, 0, 0}, o}, {o, Vec3{length, 0, 0}}, {o, Vec3{length * std::cos(a), length * std::sin(a), 0}}};
  const double h = 0.5 * a;
  return {{Vec3{-length, 0, 0}, o},
          {o, Vec3{length * std::cos(h), length * std::sin(h), 0}},
          {o, Vec3{length * std::cos(h), -length * std::sin(h), 0}}};
}

Mesh makeFiberBranch(double r, double length, double angleDeg, int segments, BranchLayout layout,
                     double junctionRadius) {
  const auto seg = fiberBranchSegments(length, angleDeg, layout);
  const double rj = std::max(junctionRadius, r);
  auto sdf = [&](const Vec3& p) {
    double d = segmentDistance(p, seg[0][0], seg[0][1]);
    for (size_t i = 1; i < seg.size(); ++i) d = std::min(d, segmentDistance(p, seg[i][0], seg[i][1]));
    return rj > r ? std::min(d - r, norm(p) - rj) : d - r;  // the ball only when it reaches beyond the fibre
  };
  double cell = 2 * kPi * r / segments, pad = rj + 2 * cell;
  Vec3 lo{0, 0, -pad}, hi{0, 0, pad};
  for (const auto& s : seg)
    for (const Vec3& p : s)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k] - pad), hi[k] = std::max(hi[k], p[k] + pad);
  return marchingTetrahedra(sdf, lo, hi, cell);
}

Mesh marchingTetrahedra(const std::function<double(const Vec3&)>& sdf, const Vec3& lo, const Vec3& hi, double cell) {
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(2, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)) + 1);
  auto gid = [&](int i, int j, int k) { return (static_cast<uint64_t>(k) * n[1] + j) * n[0] + i; };
  auto pos = [&](uint64_t g) {
    uint64_t i = g % n[0], j = (g / n[0]) % n[1], k = g / (static_cast<uint64_t>(n[0]) * n[1]);
    return Vec3{lo[0] + i * cell, lo[1] + j * cell, lo[2] + k * cell};
  };
  std::vector<double> f(static_cast<size_t>(n[0]) * n[1] * n[2]);
  for (uint64_t g = 0; g < f.size(); ++g) {
    double v = sdf(pos(g));
    f[g] = v == 0 ? 1e-300 : v;  // never exactly on the surface: keeps the result manifold
  }
  Mesh m;
  std::unordered_map<uint64_t, uint32_t> edgeVertex;
  auto cut = [&](uint64_t a, uint64_t b) {
    uint64_t key = std::min(a, b) * f.size() + std::max(a, b);
    auto it = edgeVertex.find(key);
    if (it != edgeVertex.end()) return it->second;
    double t = std::clamp(f[a] / (f[a] - f[b]), 0.01, 0.99);
    Vec3 pa = pos(a), pb = pos(b);
    m.vertices.push_back(add(pa, mul(sub(pb, pa), t)));
    uint32_t id = static_cast<uint32_t>(m.vertices.size() - 1);
    edgeVertex.emplace(key, id);
    return id;
  };
  const uint64_t maxTriangles = resourceLimits().maxTriangles;
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c, const Vec3& outward) {
    if (m.triangles.size() >= maxTriangles) checkBuild("marching-tetrahedra surface", m.triangles.size() + 1.0);
    Vec3 nrm = cross(sub(m.vertices[b], m.vertices[a]), sub(m.vertices[c], m.vertices[a]));
    if (dot(nrm, outward) < 0) std::swap(b, c);
    m.triangles.push_back({a, b, c});
  };
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int k = 0; k + 1 < n[2]; ++k)
    for (int j = 0; j + 1 < n[1]; ++j)
      for (int i = 0; i + 1 < n[0]; ++i) {
        uint64_t c[8];
        int inside = 0;
        for (int b = 0; b < 8; ++b) {
          c[b] = gid(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
          inside += f[c[b]] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kTets) {
          uint64_t in[4], out[4];
          int ni = 0, no = 0;
          for (int q = 0; q < 4; ++q) (f[c[tet[q]]] < 0 ? in[ni++] : out[no++]) = c[tet[q]];
          if (ni == 0 || no == 0) continue;
          Vec3 ci{0, 0, 0}, co{0, 0, 0};
          for (int q = 0; q < ni; ++q) ci = add(ci, mul(pos(in[q]), 1.0 / ni));
          for (int q = 0; q < no; ++q) co = add(co, mul(pos(out[q]), 1.0 / no));
          Vec3 outward = sub(co, ci);
          if (ni == 1) {
            emit(cut(in[0], out[0]), cut(in[0], out[1]), cut(in[0], out[2]), outward);
          } else if (no == 1) {
            emit(cut(out[0], in[0]), cut(out[0], in[1]), cut(out[0], in[2]), outward);
          } else {  // quad (a c, a d, b d, b c) with a, b inside
            uint32_t ac = cut(in[0], out[0]), ad = cut(in[0], out[1]), bd = cut(in[1], out[1]), bc = cut(in[1], out[0]);
            emit(ac, ad, bd, outward);
            emit(ac, bd, bc, outward);
          }
        }
      }
  orientOutward(m);
  return m;
}

}  // namespace fluorosim
