#include "sandfish/contact/prism.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sandfish/errors.hpp"
#include "sandfish/linalg.hpp"

namespace sandfish::contact {

namespace {
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
using sandfish::cross;
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

// Newell's method: a robust outward normal for a planar polygon.
V3 polygon_normal(const std::vector<V3>& v, const std::vector<int>& idx) {
  V3 n{0, 0, 0};
  for (size_t i = 0; i < idx.size(); ++i) {
    const V3& a = v[idx[i]];
    const V3& b = v[idx[(i + 1) % idx.size()]];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double l = norm(n);
  return {n[0] / l, n[1] / l, n[2] / l};
}
}  // namespace

Prism segment_prism(const body::SegmentedBody& b, int k) {
  const auto& s = b.segments[k];
  const auto& A = s.end0.polygon;  // at x0, counter-clockwise about +x
  const auto& B = s.end1.polygon;  // at x1
  if (A.size() != B.size() || A.size() < 3)
    throw IoError("segment " + std::to_string(k) +
                  ": its end sections have different vertex counts; a segment must be a prism "
                  "(the same convex outline at both ends, scaled or shifted)");
  Prism p;
  const size_t n = A.size();
  for (const auto& q : A) p.verts.push_back({s.x0 - s.com[0], q[0] - s.com[1], q[1] - s.com[2]});
  // Both hulls start at their lowest-(y, z) vertex and run counter-clockwise: matched.
  for (size_t i = 0; i < n; ++i) {
    const auto& q = B[i];
    p.verts.push_back({s.x1 - s.com[0], q[0] - s.com[1], q[1] - s.com[2]});
  }
  // Caps: end0 faces -x (reverse order), end1 faces +x.
  Prism::Face c0, c1;
  for (size_t i = 0; i < n; ++i) {
    c0.idx.push_back(static_cast<int>(n - 1 - i));
    c1.idx.push_back(static_cast<int>(n + i));
  }
  c0.kind = k == 0 ? FaceKind::TailCap : FaceKind::Joint;
  c1.kind = k + 1 == static_cast<int>(b.segments.size()) ? FaceKind::SnoutCap : FaceKind::Joint;
  p.faces.push_back(c0);
  p.faces.push_back(c1);
  for (size_t i = 0; i < n; ++i) {
    const int a0 = static_cast<int>(i), a1 = static_cast<int>((i + 1) % n);
    Prism::Face f;
    f.idx = {a0, a1, a1 + static_cast<int>(n), a0 + static_cast<int>(n)};
    f.kind = FaceKind::Side;
    p.faces.push_back(f);
    p.edges.push_back({a0, a1});
    p.edges.push_back({a0 + static_cast<int>(n), a1 + static_cast<int>(n)});
    p.edges.push_back({a0, a0 + static_cast<int>(n)});
  }
  for (auto& f : p.faces) {
    f.normal = polygon_normal(p.verts, f.idx);
    f.offset = dot(f.normal, p.verts[f.idx[0]]);
    if (f.kind == FaceKind::Side && std::abs(f.normal[2]) > std::abs(f.normal[1]))
      f.kind = FaceKind::TopBottom;
  }
  return p;
}

namespace {
// The largest signed distance of c from the face planes, and its face.
double farthest_plane(const Prism& p, const V3& c, int& face) {
  double best = -std::numeric_limits<double>::infinity();
  face = 0;
  for (size_t f = 0; f < p.faces.size(); ++f) {
    const double d = dot(p.faces[f].normal, c) - p.faces[f].offset;
    if (d > best) best = d, face = static_cast<int>(f);
  }
  return best;
}
}  // namespace

double plane_distance(const Prism& p, const V3& c) {
  int face;
  return farthest_plane(p, c, face);
}

Closest closest(const Prism& p, const V3& c) {
  // Signed distances to the face planes.
  int bf;
  const double best = farthest_plane(p, c, bf);
  if (best <= 0) {  // inside (or on the surface): out through the nearest face
    const auto& n = p.faces[bf].normal;
    return {
        {c[0] - best * n[0], c[1] - best * n[1], c[2] - best * n[2]}, n, best, p.faces[bf].kind};
  }
  // Outside: the nearest of the face interiors, edges and corners.
  Closest out{{0, 0, 0}, {0, 0, 0}, std::numeric_limits<double>::infinity(), FaceKind::Side};
  for (const auto& f : p.faces) {
    const double d = dot(f.normal, c) - f.offset;
    if (d <= 0) continue;
    const V3 q{c[0] - d * f.normal[0], c[1] - d * f.normal[1], c[2] - d * f.normal[2]};
    bool inside = true;
    for (size_t i = 0; i < f.idx.size() && inside; ++i) {
      const V3& a = p.verts[f.idx[i]];
      const V3& b = p.verts[f.idx[(i + 1) % f.idx.size()]];
      inside = dot(cross(sub(b, a), sub(q, a)), f.normal) >= 0;
    }
    if (inside && d < out.distance) out = {q, f.normal, d, f.kind};
  }
  for (const auto& e : p.edges) {
    const V3& a = p.verts[e[0]];
    const V3 ab = sub(p.verts[e[1]], a);
    const double t = std::clamp(dot(sub(c, a), ab) / dot(ab, ab), 0.0, 1.0);
    const V3 q{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
    const V3 r = sub(c, q);
    const double d = norm(r);
    if (d < out.distance) {
      // Tag with the face the centre faces most.
      double most = -1e300;
      FaceKind kind = FaceKind::Side;
      for (const auto& f : p.faces) {
        const double s = dot(f.normal, r);
        if (s > most) most = s, kind = f.kind;
      }
      out = {q, {r[0] / d, r[1] / d, r[2] / d}, d, kind};
    }
  }
  return out;
}

}  // namespace sandfish::contact
