#pragma once
// Cut a body mesh into N segments along its axis (x): each segment is the
// part of the (convex) body between two planes x = x_k, x_{k+1}. Shapes,
// centres of mass and inertia tensors come from the mesh's cross-sections;
// masses follow the paper: m_k proportional to the segment's width cubed
// (width at the segment's mid-plane), summing to the body's total mass.
#include <vector>

#include "sandfish/body/mesh.hpp"

namespace sandfish::body {

struct Segment {
  double x0 = 0, x1 = 0;  // axial extent in the body frame, m
  double length = 0;      // x1 - x0, m
  double width = 0;       // lateral extent at the mid-plane, m
  double height = 0;      // vertical extent at the mid-plane, m
  Section end0, end1;     // cross-sections at x0 and x1 (just inside the mesh)
  double volume = 0;      // m^3
  double mass = 0;        // kg
  V3 com{0, 0, 0};        // centre of mass in the body frame, m
  // Inertia tensor about the COM in body axes, kg m^2 (xx, yy, zz, xy, xz, yz).
  double Ixx = 0, Iyy = 0, Izz = 0, Ixy = 0, Ixz = 0, Iyz = 0;
};

struct SegmentedBody {
  std::vector<Segment> segments;  // tail (k = 0) to snout
  double length = 0;              // m
  double mass = 0;                // kg
};

// `n` segments of equal axial length; masses proportional to width^3 summing
// to `total_mass`.
SegmentedBody segment_body(const Mesh& mesh, int n, double total_mass);

}  // namespace sandfish::body
