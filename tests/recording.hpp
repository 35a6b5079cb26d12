#pragma once
// Synthetic swim recordings for the runs that read one (rft.kinematics,
// drag.kinematics): a rigid row of segments along a given planar path, as
// the arrays a swim run records, and written as its run.h5.
#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "sandfish/io/h5md.hpp"
#include "sandfish/run/recorded.hpp"

namespace sandfish::test {

struct PathPoint {
  std::array<double, 3> c, v;  // centre and its velocity
  double theta, omega;         // heading about z and its rate
};

// `links` segments `spacing` apart along the heading, centred on the path's
// centre, sampled every dt to t_end; each records head drag `head_drag`.
inline run::RecordedSwim record(double t_end, double dt, int links, double spacing,
                                const std::function<PathPoint(double)>& at, bool with_omega,
                                double head_drag = 0.25) {
  run::RecordedSwim r;
  r.n = links;
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) {
    const double t = i * dt;
    const PathPoint p = at(t);
    const double ax[2] = {std::cos(p.theta), std::sin(p.theta)};
    for (int k = 0; k < links; ++k) {
      const double s = (k - 0.5 * (links - 1)) * spacing;
      r.P.insert(r.P.end(), {p.c[0] + s * ax[0], p.c[1] + s * ax[1], p.c[2]});
      // v + omega z x (s axis)
      r.V.insert(r.V.end(), {p.v[0] - p.omega * s * ax[1], p.v[1] + p.omega * s * ax[0], p.v[2]});
      r.F.insert(r.F.end(), {0, 0, 0});
      if (with_omega) r.W.push_back(p.omega);
    }
    r.T.push_back(t);
    r.D.push_back(head_drag);
  }
  r.ns = r.T.size();
  return r;
}

// The same arrays as a swim's run.h5 (the observables the readers take),
// its scene's actuation at t = 0.
inline void write_recording(const std::string& path, const run::RecordedSwim& r) {
  io::RunInfo info;
  info.scene_yaml = "kind: swim\nswimmer: {actuation_start: 0}\n";
  info.author = "test";
  io::H5mdFile h5(path, info);
  const std::string g = "/observables/swimmer/";
  const hsize_t n = r.n;
  for (std::size_t i = 0; i < r.ns; ++i) {
    const auto step = static_cast<std::int64_t>(i);
    h5.append(g + "link_position", step, r.T[i], &r.P[i * n * 3], {n, 3}, "m");
    h5.append(g + "link_velocity", step, r.T[i], &r.V[i * n * 3], {n, 3}, "m s-1");
    h5.append(g + "segment_force", step, r.T[i], &r.F[i * n * 3], {n, 3}, "N");
    if (!r.W.empty()) h5.append(g + "link_omega", step, r.T[i], &r.W[i * n], {n}, "rad s-1");
    h5.append(g + "head_drag", step, r.T[i], r.D[i], "N");
  }
  h5.finish();
}

}  // namespace sandfish::test
