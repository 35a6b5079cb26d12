#pragma once
// Closed triangle meshes loaded through assimp, and their cross-sections.
// Body meshes are in the body frame: x along the axis from the tail tip to
// the snout, y lateral, z vertical (scripts/make_meshes.py).
#include <array>
#include <string>
#include <vector>

namespace sandfish::body {

using V3 = std::array<double, 3>;
using V2 = std::array<double, 2>;

struct Mesh {
  std::vector<V3> vertices;                        // m
  std::vector<std::array<unsigned, 3>> triangles;  // outward (counter-clockwise) winding
  V3 lo{}, hi{};                                   // bounding box, m
  double volume = 0;                               // m^3, > 0 for outward winding
};

// Load a mesh file (OBJ, STL, PLY, ...) and multiply coordinates by `scale`.
// Refuses (IoError naming the file) a missing or unreadable file, an empty
// mesh, an open mesh (an edge not shared by exactly two triangles), inward
// winding, and a size outside [min_size, max_size] m along x after scaling,
// suggesting the scale that would fit.
Mesh load_mesh(const std::string& path, double scale, double min_size, double max_size);

// Properties of the convex cross-section at x = c (convex hull of where the
// mesh surface crosses the plane), in the (y, z) plane.
struct Section {
  std::vector<V2> polygon;           // counter-clockwise hull
  double area = 0;                   // m^2
  V2 centroid{0, 0};                 // m
  double Iyy = 0, Izz = 0, Iyz = 0;  // m^4 about the centroid: int z^2, int y^2, int y z dA
  double width = 0, height = 0;      // extents in y and z, m
};
Section section(const Mesh& m, double x);

// Polygon area properties (exposed for tests).
Section polygon_properties(std::vector<V2> pts);

}  // namespace sandfish::body
