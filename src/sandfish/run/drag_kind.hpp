#pragma once
// Kind `drag`: a rigid rod (a mesh) moved along a prescribed path through a
// bed (docs/drag.md). No multibody: the rod is kinematic, its grain forces
// come from the body-grain contact layer (the same law as every contact,
// mu = mu_bp) and are split into long faces (sides, top, bottom) and end caps.
//
// Paths: `constant` (velocity `speed` at angle psi to the rod's axis),
// `oscillate` (y = A sin(2 pi f t) normal to the axis) and `replay` (the
// recorded in-plane motion of a run of segments of a swim: their mean
// position and the chord's heading, cubic Hermite between the samples with
// the recorded velocities as slopes). The rod holds still until
// `start_time`, with the grains it overlaps at t = 0 removed.
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sandfish/contact/body_layer.hpp"
#include "sandfish/dem/engine.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/loop.hpp"
#include "sandfish/run/placement.hpp"
#include "sandfish/scene/scene.hpp"

namespace sandfish::run {

// A planar rigid path sampled in time: centre c (x, y, z), its velocity, the
// heading theta about z and its rate; pose and velocity between samples by
// cubic Hermite interpolation (exact for cubics, error O(h^4) in position).
struct PlanarTrack {
  std::vector<double> t;                    // s, increasing
  std::vector<std::array<double, 3>> c, v;  // m, m/s
  std::vector<double> theta, omega;         // rad (unwrapped), rad/s
  struct At {
    std::array<double, 3> c, v;
    double theta, omega;
  };
  At at(double time) const;  // clamped to [t.front(), t.back()]
};

// The track of segments k0..k1 of a recorded swim: the centre is their mean
// position, the heading the chord from k0 to k1, its rate their mean
// in-plane angular velocity (from the heading's differences where the file
// has none).
struct RecordedSwim;
PlanarTrack track_of(const RecordedSwim& r, std::size_t k0, std::size_t k1);

class DragRod : public Body {
 public:
  // Places the rod and removes the grains it overlaps; from a checkpoint's
  // state (`restore`), where it was, removing nothing.
  DragRod(const scene::Scene& s, dem::Engine& engine, Console& con,
          const StateMap* restore = nullptr);
  void save(StateMap& s) const override;
  void step(dem::Engine* engine) override;
  void record(io::H5mdFile& h5, std::int64_t step, double t) override;
  void snapshot(io::H5mdFile& h5, std::int64_t step, double t) override;
  // summary["drag"] (below), the rod's overlap under summary["error"], the closing lines.
  void summarize(nlohmann::json& summary, Console& con) const override;
  nlohmann::json summary() const;
  double max_overlap() const { return max_overlap_; }

 private:
  // Pose and velocity of the rod at time t.
  void set_pose(double t);
  void restore(const StateMap& s);
  // Resistive components of the last load: (F_par, F_perp, F_z) of the long
  // faces and of the caps; par/perp are against the velocity's components
  // along and across the axis (positive = resisting), z is the lift (up > 0).
  struct Parts {
    double long_par = 0, long_perp = 0, long_z = 0, cap_par = 0, cap_perp = 0, cap_z = 0;
    double drag = 0;     // -F . v_hat, the whole rod (replay: -F . axis, as a head drag)
    double lateral = 0;  // -F . m_hat (oscillation: against the direction of positive motion)
  };
  Parts parts() const;
  // The means over the averaging window into j; returns the window's start.
  double window_means(nlohmann::json& j) const;
  void constant_summary(nlohmann::json& j) const;
  void replay_summary(nlohmann::json& j) const;
  void load_replay(const scene::Scene& s, Console& con);
  void oscillation_summary(nlohmann::json& j) const;

  const scene::Scene& s_;
  scene::DragCfg c_;
  std::unique_ptr<contact::BodyContactLayer> layer_;
  std::vector<contact::SegmentPose> poses_{1};
  std::vector<contact::SegmentLoad> loads_{1};
  contact::V3 p0_{0, 0, 0}, axis_{1, 0, 0}, move_{1, 0, 0};
  double reach_ = 0, max_overlap_ = 0;
  int contacts_ = 0;
  // replay: the followed path, its links, its start in the swim's time and
  // the offset from the rod's COM to its mid-length along its axis; the
  // swim's recorded head drag at the track's samples.
  PlanarTrack track_;
  std::size_t link0_ = 0, link1_ = 0;
  double replay_t0_ = 0, mid_offset_ = 0;
  std::vector<double> source_head_drag_;
  // The tail cap's force against the axis at each sample (a wedge's wide
  // rear face; a swimming head has the body there instead).
  std::vector<double> tail_samples_;
  // Samples after start_time: t, Parts.
  std::vector<std::pair<double, Parts>> samples_;
};

}  // namespace sandfish::run
