#include "sandfish/body/segments.hpp"

#include <cmath>

#include "sandfish/errors.hpp"

namespace sandfish::body {

SegmentedBody segment_body(const Mesh& mesh, int n, double total_mass) {
  SegmentedBody b;
  const double x_lo = mesh.lo[0], x_hi = mesh.hi[0];
  b.length = x_hi - x_lo;
  b.mass = total_mass;
  const double h = b.length / n;
  const double eps = 1e-9 * b.length;  // end sections just inside the mesh
  // 4-point Gauss-Legendre on each segment: exact for the quintic integrands of
  // a linearly tapering section, and the mesh's kinks fall on segment ends.
  static constexpr double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                   0.8611363115940526};
  static constexpr double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                   0.3478548451374538};
  double wsum = 0;
  for (int k = 0; k < n; ++k) {
    Segment s;
    s.x0 = x_lo + k * h;
    s.x1 = x_lo + (k + 1) * h;
    s.length = h;
    s.end0 = section(mesh, std::max(s.x0, x_lo + eps));
    s.end1 = section(mesh, std::min(s.x1, x_hi - eps));
    const Section mid = section(mesh, 0.5 * (s.x0 + s.x1));
    s.width = mid.width;
    s.height = mid.height;
    if (!(mid.area > 0))
      throw IoError("the body mesh has no cross-section at x = " +
                    std::to_string(0.5 * (s.x0 + s.x1)));
    // Geometric moments (unit density) about the body-frame origin.
    double V = 0, Mx = 0, My = 0, Mz = 0, Sxx = 0, Syy = 0, Szz = 0, Sxy = 0, Sxz = 0, Syz = 0;
    for (int q = 0; q < 4; ++q) {
      const double x = 0.5 * (s.x0 + s.x1) + 0.5 * h * gx[q], w = 0.5 * h * gw[q];
      const Section c = section(mesh, x);
      const double A = c.area, cy = c.centroid[0], cz = c.centroid[1];
      V += w * A;
      Mx += w * A * x;
      My += w * A * cy;
      Mz += w * A * cz;
      Sxx += w * A * x * x;
      Syy += w * (c.Izz + A * cy * cy);  // int y^2 dV
      Szz += w * (c.Iyy + A * cz * cz);  // int z^2 dV
      Sxy += w * x * A * cy;
      Sxz += w * x * A * cz;
      Syz += w * (c.Iyz + A * cy * cz);
    }
    s.volume = V;
    s.com = {Mx / V, My / V, Mz / V};
    // Inertia about the COM per unit density, scaled by the density once the mass is known.
    const double cx = s.com[0], cy = s.com[1], cz = s.com[2];
    const double yy = Syy - V * cy * cy, zz = Szz - V * cz * cz, xx = Sxx - V * cx * cx;
    s.Ixx = yy + zz;
    s.Iyy = xx + zz;
    s.Izz = xx + yy;
    s.Ixy = -(Sxy - V * cx * cy);
    s.Ixz = -(Sxz - V * cx * cz);
    s.Iyz = -(Syz - V * cy * cz);
    wsum += s.width * s.width * s.width;
    b.segments.push_back(s);
  }
  for (auto& s : b.segments) {
    s.mass = total_mass * s.width * s.width * s.width / wsum;
    const double rho = s.mass / s.volume;
    for (double* I : {&s.Ixx, &s.Iyy, &s.Izz, &s.Ixy, &s.Ixz, &s.Iyz}) *I *= rho;
  }
  return b;
}

}  // namespace sandfish::body
