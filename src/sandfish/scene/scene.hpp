#pragma once
// The typed, validated, immutable scene: what the run builds and measures.
// Built from a resolved scene tree (schema.hpp); every value is SI.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/scene/value.hpp"

namespace sandfish::scene {

using Vec3 = std::array<double, 3>;

struct TimeCfg {
  double duration = 0.1;          // s
  std::optional<double> dt;       // s; empty = auto
  double steps_per_contact = 50;  // used by dt: auto
  double min_steps_per_contact = 10;
  double impact_speed = 1.0;  // m/s
  SourceMark dt_mark;         // where dt was set (for refusals)
};

struct MaterialCfg {
  double density = 2470, k = 2e6, G_n = 15, mu_pp = 0.10, mu_pw = 0.10, mu_bp = 0.27;
  double slip_kappa = 0.1;
};

struct GrainsCfg {
  std::vector<double> diameter;  // 1 or N
  std::vector<Vec3> positions, velocities, angular_velocities;
};

struct PourCfg {
  std::vector<double> diameters, fractions;
  std::int64_t count = 0;
  double volume_fraction = 0.6, spacing = 1.15, jitter = 0.05, drop_speed = 0;
  std::optional<double> target_height;
  double settle_speed = 0.01, settle_quantile = 1.0, settle_time_max = 3.0, relax_time = 0.05;
};

struct SwimmerCfg {
  std::string body = "tapered";
  std::string mesh;  // resolved path of the mesh file
  double scale = 0.001;
  int segments = 60;
  double mass = 0.014, a_over_lambda = 0.22, frequency = 4, periods = 1;
  double incline_deg = 0, heading_deg = 0, actuation_start = 0;
  Vec3 position{0, 0, 0};
  std::string solver = "mlcp";
  int solver_iterations = 100;
  int steps_per_cycle = 2500;
  double max_tracking_error = 0.01;  // rad
  std::optional<double> depth;       // swim: top of the body below the bed surface, m
  int coupling_substeps = 1;         // swim: DEM steps per multibody step
  double active_margin = 0;          // swim: active region around the body, m (0: every grain)
};

struct RftCfg {
  std::string model = "3dof";
  double depth = 0.047;
  int cycles = 3, steps_per_cycle = 200;
  std::string kinematics;  // a swim run's run.h5: RFT along its kinematics
  std::array<double, 4> body_law{5.57, 2.30, -1.74, 1.93}, head_law{19.52, 1.24, -0.99, 0.14};
};

struct DragCfg {
  std::string rod = "square_4cm";
  std::string mesh;  // resolved path of the mesh file
  double scale = 0.001, depth = 0.076;
  Vec3 position{0.1, 0.075, 0};
  std::string motion = "constant";
  double speed = 0.01, angle_deg = 90, heading_deg = 0;
  double amplitude = 0.0159, frequency = 1;
  double start_time = 0.02, average_from = 0.5, active_margin = 0.03;
};

struct BedCfg {
  std::string file;
};

struct OutputCfg {
  std::string dir;
  double thermo_interval = 0.01, observables_interval = 0.001, snapshot_interval = 0;
  double checkpoint_interval = 600;
};

struct Scene {
  std::string source;  // scene file path ("" for inline text)
  std::string kind;
  std::string name;
  std::uint64_t seed = 1;
  int threads = 0;
  TimeCfg time;
  MaterialCfg material;
  Vec3 gravity{0, 0, -9.81};
  Vec3 container{0.35, 0.15, 0.10};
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

}  // namespace sandfish::scene
