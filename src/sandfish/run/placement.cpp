#include "sandfish/run/placement.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "sandfish/errors.hpp"

namespace sandfish::run {

dem::Region region_around(const std::vector<contact::SegmentPose>& poses, double reach,
                          double margin) {
  dem::Region r{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (const auto& p : poses)
    for (int d = 0; d < 3; ++d) {
      r.lo[d] = std::min(r.lo[d], p.pos[d] - reach - margin);
      r.hi[d] = std::max(r.hi[d], p.pos[d] + reach + margin);
    }
  r.hi[2] = 1e300;  // the whole column above: the free surface moves
  return r;
}

double smallest_diameter(const dem::Engine& e) {
  const auto& r = e.grains().r;
  return r.empty() ? 0.0 : 2 * *std::min_element(r.begin(), r.end());
}

std::size_t remove_overlapping(contact::BodyContactLayer& layer, dem::Engine& e,
                               const std::vector<contact::SegmentPose>& poses) {
  const auto inside = layer.overlapping(e, poses);
  std::vector<char> keep(e.grains().size(), 1);
  for (auto i : inside) keep[i] = 0;
  auto& g = e.grains_mutable();
  g.filter(keep);
  g.renumber();
  e.invalidate();
  return inside.size();
}

void check_active_margin(const scene::Scene& s, const std::string& key, double margin,
                         const dem::Engine& e) {
  const double need = 2 * e.max_radius() + e.params().skin;
  if (margin > 0 && margin < need)
    throw SceneError(s.resolved.at_path(key)->mark, key,
                     fmt::format("{:g} m is less than a grain diameter plus the skin ({:g} m): "
                                 "grains touching the body would be frozen. Use at least {:g} m "
                                 "(docs/stability.md measures the error), or 0 to integrate "
                                 "every grain",
                                 margin, need, need));
}

}  // namespace sandfish::run
