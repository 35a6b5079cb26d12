#pragma once
// Kind `swim`: the sandfish in a granular bed (docs/contact.md, "coupling").
//
// Set-up: the swimmer in its t = 0 shape with its top `swimmer.depth` below
// the bed surface; grains that overlap it removed; the body holds its shape
// until `swimmer.actuation_start` (the paper's 0.3 s of settling).
// One coupled step: grains kick and drift; every `coupling_substeps` DEM
// steps the multibody steps once with the grain loads averaged over those
// steps (in between the segments move with their velocities); the force pass
// evaluates grain-grain, wall and body-grain contacts; grains kick.
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/body/segments.hpp"
#include "sandfish/contact/body_layer.hpp"
#include "sandfish/dem/engine.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/loop.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/swimmer/multibody.hpp"

namespace sandfish::run {

// The swimmer series that vacuum and swim runs share, under
// /observables/swimmer/: com_position, com_velocity, joint_angle,
// joint_angle_prescribed, joint_torque.
void record_swimmer(io::H5mdFile& h5, const swimmer::Swimmer& sw, std::int64_t step, double t);

// Where the body meets the grains' container: the first segment (tail k = 0
// to snout) whose box reaches within `clearance` of the floor or a side
// wall, said as "segment k ... reaches z = ... m, within ... of the floor"
// and the wall's name; empty when every segment is inside. The body touches
// only grains, never the walls, so a body there would pass through them.
struct WallReach {
  std::string wall;    // "floor", "wall at x = 0", ...
  std::string detail;  // which segment, where
};
std::optional<WallReach> body_at_wall(const std::vector<contact::SegmentPose>& poses,
                                      const std::vector<body::Segment>& segments,
                                      const std::array<double, 3>& box, double clearance);

class SwimCoupling : public Body {
 public:
  // Places the swimmer and removes the grains it overlaps (call before any
  // output); from a checkpoint's state (`restore`), rebuilds it where it was
  // and removes nothing.
  SwimCoupling(const scene::Scene& s, dem::Engine& engine, Console& con,
               const StateMap* restore = nullptr);
  void save(StateMap& s) const override;
  // One coupled step of the engine and the swimmer.
  void step(dem::Engine* engine) override;
  // Swimmer time series at the current step.
  void record(io::H5mdFile& h5, std::int64_t step, double t) override;
  void snapshot(io::H5mdFile& h5, std::int64_t step, double t) override;
  // summary["swim"] (the measurements below), its error indicators under
  // summary["error"], and the closing lines.
  void summarize(nlohmann::json& summary, Console& con) const override;
  // Swimming measurements over whole cycles after actuation.
  nlohmann::json summary() const;
  double max_overlap() const { return max_overlap_; }
  const swimmer::Swimmer& swimmer() const { return *sw_; }

 private:
  void refresh_poses();
  // Stops the run (InstabilityError) once the body reaches a wall.
  void check_inside(const dem::Engine& e) const;
  void restore(const StateMap& s);
  swimmer::V3 origin_{0, 0, 0};  // the swimmer's placement (tail tip at t = 0)
  void extrapolate(double dt);
  // Sets the engine's active region around the body (no-op when margin_ is 0).
  void update_region(dem::Engine& e) const;

  const scene::Scene& s_;
  std::unique_ptr<swimmer::Swimmer> sw_;
  std::unique_ptr<contact::BodyContactLayer> layer_;
  std::vector<contact::SegmentPose> poses_;
  std::vector<body::Segment> segments_;  // the segments' shapes (the wall check)
  std::vector<contact::SegmentLoad> loads_, acc_;
  int substeps_ = 1, count_ = 0;
  double margin_ = 0, reach_ = 0;  // active region margin; largest segment half-diagonal, m
  std::uint64_t steps_ = 0;
  double max_overlap_ = 0, max_track_ = 0;
  int contacts_ = 0;
  // Measurements (DESIGN.md section 4).
  struct Instant {
    std::vector<double> segment_power;  // W, -(F.v + T.w) of each segment
    double medium_power = 0, head_power = 0, head_drag = 0;
    contact::V3 net_force{0, 0, 0};  // N, in-plane sum over the segments
  };
  struct Sums {  // integrals since actuation
    double actuator_work = 0, medium_work = 0, head_work = 0, head_drag_impulse = 0;
    contact::V3 net_impulse{0, 0, 0};
  };
  struct Mark {  // state at a cycle boundary
    double t = 0, body_energy = 0;
    dem::Ledger medium;  // the grains' energy account
    contact::V3 com{0, 0, 0}, com_vel{0, 0, 0};
    Sums sums;
  };
  struct Sample {  // at every multibody step after actuation
    double t = 0;
    contact::V3 v{0, 0, 0}, axis{0, 0, 0};  // COM velocity; tail-to-snout vector
  };
  void instant(Instant& m) const;
  void measure(const dem::Engine& e, bool stepped);
  void oscillation_summary(nlohmann::json& j, const Mark& a, const Mark& b, const contact::V3& ex,
                           const contact::V3& ey, double v) const;
  void force_summary(nlohmann::json& j, const Mark& a, const Mark& b, const contact::V3& ex) const;
  void power_summary(nlohmann::json& j, const Mark& a, const Mark& b, int cycles, double v) const;
  void energy_summary(nlohmann::json& j, const Mark& a, const Mark& b, double W_act) const;
  double body_energy() const;
  std::vector<double> seg_mass_, seg_izz_;
  double snout_cap_offset_ = 0;  // m, snout segment's COM to its end cap
  Sums acc_sum_;
  std::vector<Mark> marks_;
  std::vector<Sample> samples_;
  double act_power_ = 0;  // sum of tau * dbeta/dt after the last multibody step, W
};

}  // namespace sandfish::run
