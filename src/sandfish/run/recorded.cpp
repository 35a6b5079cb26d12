#include "sandfish/run/recorded.hpp"

#include <fmt/format.h>

#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/scene/value.hpp"

namespace sandfish::run {

RecordedSwim read_recorded_swim(const std::string& src, const std::string& key,
                                std::size_t segments, Console& con) {
  io::Handle f = io::open_file(src);
  const std::string g = "/observables/swimmer/";
  std::vector<hsize_t> dp, dv, dfc;
  RecordedSwim r;
  try {
    r.P = io::read_doubles(f.get(), g + "link_position/value", &dp);
    r.V = io::read_doubles(f.get(), g + "link_velocity/value", &dv);
    r.F = io::read_doubles(f.get(), g + "segment_force/value", &dfc);
    r.T = io::read_doubles(f.get(), g + "link_position/time");
    r.D = io::read_doubles(f.get(), g + "head_drag/value");
  } catch (const IoError& e) {
    throw IoError(
        fmt::format("{}: {} is not a swim run with segment kinematics "
                    "(written by a `swim` scene of this version): {}",
                    key, src, e.what()));
  }
  // Segment angular velocities (files before link_omega existed lack them).
  try {
    r.W = io::read_doubles(f.get(), g + "link_omega/value");
  } catch (const IoError&) {
    con.line(fmt::format("Note: no link_omega in {}", src));
  }
  if (dp.size() != 3 || dv != dp || dfc != dp || (segments && dp[1] != segments))
    throw IoError(fmt::format("{}: {} holds {} segments; the scene's swimmer has {}", key, src,
                              dp.size() == 3 ? dp[1] : 0, segments));
  r.n = dp[1];
  r.ns = dp[0];
  if (r.T.size() != r.ns || r.D.size() != r.ns || (!r.W.empty() && r.W.size() != r.ns * r.n))
    throw IoError(fmt::format("{}: {} has time series of unequal lengths", key, src));
  const scene::Value src_scene =
      scene::parse_yaml(io::read_string(f.get(), "/parameters/scene"), src + ":/parameters/scene");
  const scene::Value* act = src_scene.at_path("swimmer.actuation_start");
  if (!act)
    throw IoError(fmt::format("{}: {} is not a swim run (its scene has no swimmer.actuation_start)",
                              key, src));
  r.actuation_start = std::stod(act->scalar);
  return r;
}

}  // namespace sandfish::run
