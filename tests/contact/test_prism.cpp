// Sphere-against-segment geometry: the nearest surface point on faces, edges
// and corners of box and tapered segments, centres inside, and face tags;
// checked against closed forms and against dense sampling of the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sandfish/body/mesh.hpp"
#include "sandfish/contact/prism.hpp"

using namespace sandfish;
using contact::FaceKind;
using contact::V3;

namespace {
body::SegmentedBody load(const char* name) {
  return body::segment_body(
      body::load_mesh(std::string(SANDFISH_SOURCE_DIR) + "/assets/" + name + ".obj", 1e-3, 0.01, 1),
      60, 0.014);
}
}  // namespace

TEST(Prism, BoxFacesEdgesCornersAndInside) {
  const auto b = load("uniform_body");
  const auto p = contact::segment_prism(b, 30);           // 2 x 16 x 16 mm, origin at its COM
  auto c = contact::closest(p, {0.0002, 0.0100, 0.001});  // beside the +y face
  EXPECT_NEAR(c.distance, 0.002, 1e-15);
  EXPECT_NEAR(c.normal[1], 1, 1e-15);
  EXPECT_EQ(c.kind, FaceKind::Side);
  c = contact::closest(p, {0, 0.001, 0.0095});  // above the top
  EXPECT_NEAR(c.distance, 0.0015, 1e-15);
  EXPECT_EQ(c.kind, FaceKind::TopBottom);
  c = contact::closest(p, {0.0001, 0.0090, 0.0090});  // beyond the +y +z edge
  EXPECT_NEAR(c.distance, std::hypot(0.001, 0.001), 1e-15);
  EXPECT_NEAR(c.point[1], 0.008, 1e-15);
  EXPECT_NEAR(c.point[2], 0.008, 1e-15);
  c = contact::closest(p, {0.0020, 0.0090, -0.0100});  // beyond a corner
  EXPECT_NEAR(c.distance, std::sqrt(0.001 * 0.001 + 0.001 * 0.001 + 0.002 * 0.002), 1e-15);
  c = contact::closest(p, {0, 0.0075, 0});  // inside, 0.5 mm from the +y face
  EXPECT_NEAR(c.distance, -0.0005, 1e-15);
  EXPECT_NEAR(c.normal[1], 1, 1e-15);
  c = contact::closest(p, {0, 0, 0});  // at the centre: out through the nearest face (a joint cap)
  EXPECT_NEAR(c.distance, -0.001, 1e-15);
  EXPECT_EQ(c.kind, FaceKind::Joint);
  // The body's ends are tagged as caps.
  EXPECT_EQ(contact::closest(contact::segment_prism(b, 0), {-0.003, 0, 0}).kind, FaceKind::TailCap);
  EXPECT_EQ(contact::closest(contact::segment_prism(b, 59), {0.003, 0, 0}).kind,
            FaceKind::SnoutCap);
}

TEST(Prism, TaperedSegmentsAgreeWithDenseSurfaceSampling) {
  const auto b = load("tapered_body");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k : {0, 5, 19, 52, 59}) {
    const auto p = contact::segment_prism(b, k);
    // Dense samples of the surface: every face as a bilinear patch of its quad
    // (caps as fans), 200 x 200 points each.
    std::vector<V3> samples;
    for (const auto& f : p.faces)
      for (size_t t = 1; t + 1 < f.idx.size(); ++t)
        for (int a = 0; a <= 200; ++a)
          for (int c = 0; c <= 200 - a; ++c) {
            const double wa = a / 200.0, wc = c / 200.0, w0 = 1 - wa - wc;
            const V3& A = p.verts[f.idx[0]];
            const V3& B = p.verts[f.idx[t]];
            const V3& C = p.verts[f.idx[t + 1]];
            samples.push_back({w0 * A[0] + wa * B[0] + wc * C[0], w0 * A[1] + wa * B[1] + wc * C[1],
                               w0 * A[2] + wa * B[2] + wc * C[2]});
          }
    for (int trial = 0; trial < 40; ++trial) {
      const V3 c{0.004 * u(rng), 0.012 * u(rng), 0.012 * u(rng)};
      const auto r = contact::closest(p, c);
      double dmin = 1e9;
      for (const auto& s : samples)
        dmin = std::min(dmin, std::hypot(c[0] - s[0], c[1] - s[1], c[2] - s[2]));
      if (r.distance > 0) {
        // No sampled surface point is nearer; the sampling spacing bounds the gap.
        EXPECT_LE(r.distance, dmin + 1e-12) << k;
        EXPECT_NEAR(r.distance, dmin, 1e-4) << k;
      } else {
        EXPECT_NEAR(-r.distance, dmin, 1e-4) << k;
      }
      // The point is on the surface and the normal joins it to the centre.
      EXPECT_NEAR(std::hypot(c[0] - r.point[0], c[1] - r.point[1], c[2] - r.point[2]),
                  std::abs(r.distance), 1e-12);
    }
  }
}

// The body layer's quick rejection: the largest face-plane distance never
// exceeds the distance to the (convex) prism that closest() finds (checked
// against dense sampling of the surface above), and equals it where the
// nearest point lies inside a face; inside, it is the nearest face's
// (negative) distance.
TEST(Prism, PlaneDistanceBoundsTheDistanceFromBelow) {
  const auto b = load("tapered_body");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int beyond_edge = 0, on_face = 0;
  for (int k : {0, 5, 19, 52, 59}) {
    const auto p = contact::segment_prism(b, k);
    for (int trial = 0; trial < 2000; ++trial) {
      const V3 c{0.006 * u(rng), 0.016 * u(rng), 0.016 * u(rng)};
      const auto r = contact::closest(p, c);
      const double d = contact::plane_distance(p, c);
      EXPECT_LE(d, r.distance + 1e-12 * std::abs(r.distance) + 1e-18) << k;
      if (r.distance <= 0) {
        EXPECT_EQ(d, r.distance) << k;
      } else if (std::abs(d - r.distance) <= 1e-15) {
        ++on_face;
      } else {
        ++beyond_edge;  // nearest an edge or corner: strictly farther than every plane
        EXPECT_GT(r.distance, d) << k;
      }
    }
  }
  EXPECT_GT(on_face, 100);
  EXPECT_GT(beyond_edge, 100);
}
