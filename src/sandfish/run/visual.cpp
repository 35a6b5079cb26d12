#include "sandfish/run/visual.hpp"

#include <cmath>

#include "sandfish/io/h5.hpp"

namespace sandfish::run {

std::array<double, 4> quaternion(const std::array<contact::V3, 3>& R) {
  // M(d, a) = R[a][d]: the matrix whose columns are the segment's axes.
  auto M = [&](int d, int a) { return R[a][d]; };
  const double tr = M(0, 0) + M(1, 1) + M(2, 2);
  std::array<double, 4> q;
  if (tr > 0) {
    const double s = 2 * std::sqrt(1 + tr);
    q = {0.25 * s, (M(2, 1) - M(1, 2)) / s, (M(0, 2) - M(2, 0)) / s, (M(1, 0) - M(0, 1)) / s};
  } else if (M(0, 0) > M(1, 1) && M(0, 0) > M(2, 2)) {
    const double s = 2 * std::sqrt(1 + M(0, 0) - M(1, 1) - M(2, 2));
    q = {(M(2, 1) - M(1, 2)) / s, 0.25 * s, (M(0, 1) + M(1, 0)) / s, (M(0, 2) + M(2, 0)) / s};
  } else if (M(1, 1) > M(2, 2)) {
    const double s = 2 * std::sqrt(1 + M(1, 1) - M(0, 0) - M(2, 2));
    q = {(M(0, 2) - M(2, 0)) / s, (M(0, 1) + M(1, 0)) / s, 0.25 * s, (M(1, 2) + M(2, 1)) / s};
  } else {
    const double s = 2 * std::sqrt(1 + M(2, 2) - M(0, 0) - M(1, 1));
    q = {(M(1, 0) - M(0, 1)) / s, (M(0, 2) + M(2, 0)) / s, (M(1, 2) + M(2, 1)) / s, 0.25 * s};
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (auto& x : q) x /= n;
  if (q[0] < 0)
    for (auto& x : q) x = -x;  // one of the two signs, always
  return q;
}

void record_body(io::H5mdFile& h5, const std::string& name,
                 const std::vector<contact::Prism>& prisms,
                 const std::vector<contact::SegmentPose>& poses,
                 const std::vector<contact::SegmentLoad>& loads, std::int64_t step, double t) {
  const std::size_t ns = prisms.size();
  const std::string vis = "/visual/" + name;
  if (!io::exists(h5.file(), vis + "/triangles")) {
    std::vector<std::int64_t> tri, seg;
    std::int64_t base = 0;
    for (std::size_t s = 0; s < ns; ++s) {
      for (const auto& f : prisms[s].faces)
        for (std::size_t k = 1; k + 1 < f.idx.size(); ++k) {
          tri.insert(tri.end(), {base + f.idx[0], base + f.idx[k], base + f.idx[k + 1]});
          seg.push_back(static_cast<std::int64_t>(s));
        }
      base += static_cast<std::int64_t>(prisms[s].verts.size());
    }
    io::Handle g = io::require_group(h5.file(), vis);
    io::write_ints(g, "triangles", tri, {tri.size() / 3, 3});
    io::write_ints(g, "segment", seg, {seg.size()});
    io::Handle p = io::require_group(h5.file(), "/particles/" + name);
    // H5MD: every particles group has a box; the body moves in the grains'.
    io::Handle box = io::require_group(h5.file(), "/particles/" + name + "/box");
    io::attr_int(box, "dimension", 3);
    io::attr_strings(box, "boundary", {"none", "none", "none"});
    if (io::exists(h5.file(), "/particles/grains/box/edges"))
      io::write_doubles(box, "edges", io::read_doubles(h5.file(), "/particles/grains/box/edges"),
                        {3}, "m");
    std::vector<std::int64_t> id(ns);
    for (std::size_t s = 0; s < ns; ++s) id[s] = static_cast<std::int64_t>(s);
    io::write_ints(p, "id", id, {ns});
  }
  std::vector<double> verts, pos, quat, vel, force, torque;
  for (std::size_t s = 0; s < ns; ++s) {
    const auto& P = poses[s];
    for (const auto& v : prisms[s].verts)
      for (int d = 0; d < 3; ++d)
        verts.push_back(P.pos[d] + P.R[0][d] * v[0] + P.R[1][d] * v[1] + P.R[2][d] * v[2]);
    const auto q = quaternion(P.R);
    pos.insert(pos.end(), P.pos.begin(), P.pos.end());
    quat.insert(quat.end(), q.begin(), q.end());
    vel.insert(vel.end(), P.vel.begin(), P.vel.end());
    force.insert(force.end(), loads[s].force.begin(), loads[s].force.end());
    torque.insert(torque.end(), loads[s].torque.begin(), loads[s].torque.end());
  }
  h5.append(vis + "/vertices", step, t, verts.data(), {verts.size() / 3, 3}, "m");
  const std::string p = "/particles/" + name;
  h5.append(p + "/position", step, t, pos.data(), {ns, 3}, "m");
  h5.append(p + "/orientation", step, t, quat.data(), {ns, 4}, "");
  h5.append(p + "/velocity", step, t, vel.data(), {ns, 3}, "m s-1");
  h5.append(p + "/force", step, t, force.data(), {ns, 3}, "N");
  h5.append(p + "/torque", step, t, torque.data(), {ns, 3}, "N m");
}

}  // namespace sandfish::run
