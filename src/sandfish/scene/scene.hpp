#pragma once
// The typed, validated, immutable scene: what the run builds and measures.
// Built from a resolved scene tree (schema.hpp); every value is SI. The
// structs carry no defaults: build_scene() fills every field from the
// resolved tree, where the schema put each default (written once, in
// scene/schema.cpp or sandfish/defaults.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/rft/rft.hpp"
#include "sandfish/scene/value.hpp"

namespace sandfish::scene {

using Vec3 = std::array<double, 3>;

struct TimeCfg {
  double duration{};           // s
  std::optional<double> dt;    // s; empty = auto
  double steps_per_contact{};  // used by dt: auto
  double min_steps_per_contact{};
  double impact_speed{};    // m/s
  double neighbour_skin{};  // m: Verlet skin of the grain neighbour list
  SourceMark dt_mark;       // where dt was set (for refusals)
};

struct MaterialCfg {
  double density{}, k{}, G_n{}, mu_pp{}, mu_pw{}, mu_bp{};
  double slip_kappa{};
  std::string contact_law{};  // paper | hertz_mindlin
  double poisson_ratio{}, rolling_friction{};
};

struct GrainsCfg {
  std::vector<double> diameter;  // 1 or N
  std::vector<Vec3> positions, velocities, angular_velocities;
};

struct PourCfg {
  std::vector<double> diameters, fractions;
  std::int64_t count{};
  double volume_fraction{}, spacing{}, jitter{}, drop_speed{};
  std::optional<double> target_height;
  std::optional<double> preparation_friction;    // auto: the working law's (or 0.5 with a target)
  std::optional<double> target_volume_fraction;  // interior phi; auto: whatever the pour gives
  double target_tolerance{}, anneal_rate{};
  double settle_speed{}, settle_quantile{}, settle_time_max{}, relax_time{};
};

struct SwimmerCfg {
  std::string body{};
  std::string mesh;  // resolved path of the mesh file
  double scale{};
  int segments{};
  double mass{}, a_over_lambda{}, frequency{}, periods{};
  double incline_deg{}, heading_deg{}, actuation_start{};
  Vec3 position{};
  std::string solver{};
  int solver_iterations{};
  int steps_per_cycle{};
  double max_tracking_error{};  // rad
  std::optional<double> depth;  // swim: top of the body below the bed surface, m
  int coupling_substeps{};      // swim: DEM steps per multibody step
  double active_margin{};       // swim: active region around the body, m (0: every grain)
};

struct RftCfg {
  std::string model{};
  double depth{};
  int cycles{}, steps_per_cycle{};
  std::string kinematics;                // a swim run's run.h5: RFT along its kinematics
  rft::ForceLaw body_law{}, head_law{};  // every field, rate included, from the tree
  double law_speed{};                    // m/s, the speed the laws hold at
};

struct DragCfg {
  std::string rod{};
  std::string mesh;  // resolved path of the mesh file
  double scale{}, depth{};
  Vec3 position{};
  std::string motion{};
  double speed{}, angle_deg{}, heading_deg{};
  double amplitude{}, frequency{};
  double start_time{}, average_from{}, active_margin{};
  // replay: the rod follows links first_link..last_link (negative: counted
  // from the snout, -1 the snout) of the swim run `kinematics` (its run.h5)
  // from its time replay_from (negative: its actuation start) on.
  std::string kinematics;
  int first_link{}, last_link{};
  double replay_from{};
};

struct BedCfg {
  std::string file;
  std::string format;    // sandfish | lammps-data | csv (auto resolved by extension)
  double length_unit{};  // m per file unit (LAMMPS, CSV)
};

struct OutputCfg {
  std::string dir;
  double thermo_interval{}, observables_interval{}, snapshot_interval{};
  double checkpoint_interval{};
  std::vector<std::string> snapshot_fields;  // force, coordination
};

struct Scene {
  std::string source;  // scene file path ("" for inline text)
  std::string kind;
  std::string name;
  std::uint64_t seed{};
  int threads{};
  TimeCfg time;
  MaterialCfg material;
  Vec3 gravity{};
  Vec3 container{};
  std::optional<GrainsCfg> grains;
  std::optional<PourCfg> pour;
  std::optional<BedCfg> bed;
  std::optional<SwimmerCfg> swimmer;
  std::optional<RftCfg> rft;
  std::optional<DragCfg> drag;
  OutputCfg output;
  Value resolved;             // the resolved tree (defaults filled in)
  std::string resolved_yaml;  // the same as YAML text, stored in every output
};

// Load, merge `base:` chain, apply overrides, validate, and build a Scene.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from text (tests); `origin` names the text in errors.
Scene scene_from_text(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides = {});
// Build from an already merged tree.
Scene build_scene(const Value& merged, const std::string& source);

// Keys a resumed run may change: when to stop (time.duration, the settle
// criteria), what and where to write (output.*), threads and name. Any other
// key changes the physics of the state in the checkpoint.
bool may_change_on_resume(const std::string& dotted);
// The first key (dotted path) at which the scene that wrote a checkpoint
// (`old_yaml`, its resolved YAML) and `now` differ in a way that
// may_change_on_resume refuses; empty when the checkpoint may be continued.
std::string resume_conflict(const std::string& old_yaml, const Scene& now);

// Two numbers written differently ("0.10", "0.1") that are the same value.
bool same_number(const std::string& a, const std::string& b);
// The first dotted key at which two scene trees differ, skipping the keys
// `ignored` accepts (their whole subtree); "" when they agree.
std::string first_difference(const Value& a, const Value& b,
                             const std::function<bool(const std::string&)>& ignored,
                             const std::string& path = "");

}  // namespace sandfish::scene
