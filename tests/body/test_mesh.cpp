// Body meshes: loading and validation through assimp, cross-sections, and
// segment mass properties against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sandfish/body/mesh.hpp"
#include "sandfish/body/segments.hpp"
#include "sandfish/contact/prism.hpp"
#include "sandfish/errors.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

namespace {
const std::string kAssets = std::string(SANDFISH_SOURCE_DIR) + "/assets/";

std::string load_error(const std::string& path, double scale = 1) {
  try {
    body::load_mesh(path, scale, 0.01, 1.0);
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Mesh, BodiesAreClosedWithThePaperDimensions) {
  for (const char* name : {"uniform_body", "tapered_body"}) {
    const auto m = body::load_mesh(kAssets + name + ".obj", 1e-3, 0.01, 1);
    EXPECT_NEAR(m.hi[0] - m.lo[0], 0.12, 1e-12) << name;
    EXPECT_NEAR(m.hi[1] - m.lo[1], 0.016, 1e-12) << name;
    EXPECT_NEAR(m.hi[2] - m.lo[2], 0.016, 1e-12) << name;
  }
  const auto u = body::load_mesh(kAssets + "uniform_body.obj", 1e-3, 0.01, 1);
  EXPECT_NEAR(u.volume, 0.12 * 0.016 * 0.016, 1e-15);
  // Tapered: two trapezoids (0.2 -> 1.6 cm over 4 cm and 1.6 -> 0.2 cm over 2 cm) and a 6 cm box.
  const auto t = body::load_mesh(kAssets + "tapered_body.obj", 1e-3, 0.01, 1);
  const double area = 0.5 * (0.002 + 0.016) * 0.04 + 0.016 * 0.06 + 0.5 * (0.016 + 0.002) * 0.02;
  EXPECT_NEAR(t.volume, area * 0.016, 1e-15);
}

TEST(Mesh, TaperedCrossSectionsFollowThePaperOutline) {
  const auto m = body::load_mesh(kAssets + "tapered_body.obj", 1e-3, 0.01, 1);
  auto width = [](double s) {  // s = position along the body, 0 tail .. 1 snout
    if (s < 1.0 / 3) return 0.002 + (0.016 - 0.002) * s * 3;
    if (s < 5.0 / 6) return 0.016;
    return 0.016 - (0.016 - 0.002) * (s - 5.0 / 6) * 6;
  };
  for (double s : {0.05, 0.2, 0.33, 0.5, 0.8, 0.9, 0.99}) {
    const auto c = body::section(m, 0.12 * s);
    EXPECT_NEAR(c.width, width(s), 1e-12) << s;
    EXPECT_NEAR(c.height, 0.016, 1e-12) << s;
    EXPECT_NEAR(c.area, width(s) * 0.016, 1e-14) << s;
    EXPECT_NEAR(c.Izz, 0.016 * std::pow(width(s), 3) / 12, 1e-18) << s;  // int y^2 dA
  }
}

TEST(Mesh, CylinderSectionIsACircle) {
  const auto m = body::load_mesh(kAssets + "rod_cylinder_4cm.obj", 1e-3, 0.01, 1);
  const auto c = body::section(m, 0.02);
  // A regular 64-gon inscribed in r = 8 mm: area (64/2) r^2 sin(2 pi / 64), to the
  // 32-bit float precision in which assimp stores vertices.
  const double gon = 32 * 0.008 * 0.008 * std::sin(2 * std::numbers::pi / 64);
  EXPECT_NEAR(c.area, gon, 1e-6 * gon);
  EXPECT_NEAR(c.area / (std::numbers::pi * 0.008 * 0.008), 1.0, 2e-3);
}

// Every rod of the drag kind is one prism segment: the same outline at both
// ends (the cylinder's 64-gon, the squares' 4 corners), whatever rounding
// the slices just inside its end caps meet.
TEST(Segments, EveryRodIsOnePrism) {
  for (const auto& [name, corners] :
       {std::pair{"rod_square_4cm", 4}, {"rod_square_10cm", 4}, {"rod_cylinder_4cm", 64}}) {
    const auto rod =
        body::segment_body(body::load_mesh(kAssets + name + ".obj", 1e-3, 0.005, 1.0), 1, 1.0);
    const auto& s = rod.segments[0];
    EXPECT_EQ(s.end0.polygon.size(), static_cast<size_t>(corners)) << name;
    EXPECT_EQ(s.end1.polygon.size(), static_cast<size_t>(corners)) << name;
    EXPECT_NO_THROW(contact::segment_prism(rod, 0)) << name;
  }
}

TEST(Mesh, BadMeshesAreRefusedClearly) {
  const fs::path dir = fs::path(SANDFISH_TEST_OUT) / "meshes";
  fs::create_directories(dir);
  EXPECT_EQ(load_error((dir / "nothing.obj").string()),
            (dir / "nothing.obj").string() + ": mesh file not found");
  std::ofstream(dir / "empty.obj") << "# nothing\n";
  EXPECT_NE(load_error((dir / "empty.obj").string()).find("cannot read mesh"), std::string::npos)
      << load_error((dir / "empty.obj").string());
  std::ofstream(dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string pts = load_error((dir / "points.obj").string());
  EXPECT_TRUE(pts.find("no triangles") != std::string::npos ||
              pts.find("cannot read mesh") != std::string::npos)
      << pts;
  // A box with its top missing.
  std::ofstream(dir / "open.obj")
      << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
         "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  EXPECT_NE(load_error((dir / "open.obj").string(), 0.1).find("not closed"), std::string::npos)
      << load_error((dir / "open.obj").string(), 0.1);
  // The uniform body (in millimetres) read with scale 1: 120 m long.
  const std::string e = load_error(kAssets + "uniform_body.obj", 1);
  EXPECT_NE(e.find("120 m long"), std::string::npos) << e;
  EXPECT_NE(e.find("set scale"), std::string::npos) << e;
}

TEST(Segments, UniformBodyMatchesBoxClosedForms) {
  const auto m = body::load_mesh(kAssets + "uniform_body.obj", 1e-3, 0.01, 1);
  const auto b = body::segment_body(m, 60, 0.014);
  ASSERT_EQ(b.segments.size(), 60u);
  const double mk = 0.014 / 60, l = 0.002, w = 0.016, h = 0.016;
  for (int k = 0; k < 60; ++k) {
    const auto& s = b.segments[k];
    EXPECT_NEAR(s.mass, mk, 1e-15);
    EXPECT_NEAR(s.com[0], (k + 0.5) * l, 1e-14);
    EXPECT_NEAR(s.com[1], 0, 1e-15);
    EXPECT_NEAR(s.Ixx, mk * (w * w + h * h) / 12, 1e-16);
    EXPECT_NEAR(s.Iyy, mk * (l * l + h * h) / 12, 1e-16);
    EXPECT_NEAR(s.Izz, mk * (l * l + w * w) / 12, 1e-16);
    EXPECT_NEAR(s.Ixy, 0, 1e-20);
  }
}

TEST(Segments, TaperedMassesScaleAsWidthCubed) {
  const auto m = body::load_mesh(kAssets + "tapered_body.obj", 1e-3, 0.01, 1);
  const auto b = body::segment_body(m, 60, 0.014);
  double total = 0;
  for (const auto& s : b.segments) total += s.mass;
  EXPECT_NEAR(total, 0.014, 1e-15);
  // Issue #4: the tip segments weigh about 1/316 of a middle segment.
  EXPECT_NEAR(b.segments[30].mass / b.segments[0].mass, 316, 1);
  EXPECT_NEAR(b.segments[30].mass / b.segments[59].mass,
              std::pow(0.016 / (0.002 + 0.014 * 0.5 / 10), 3), 1e-6);
  // A tapering segment's COM sits towards its wider end.
  EXPECT_GT(b.segments[0].com[0], 0.5 * (b.segments[0].x0 + b.segments[0].x1));
  EXPECT_LT(b.segments[59].com[0], 0.5 * (b.segments[59].x0 + b.segments[59].x1));
}
