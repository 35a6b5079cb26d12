#include "sandfish/scene/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "sandfish/defaults.hpp"
#include "sandfish/rft/rft.hpp"

namespace sandfish::scene {
namespace fs = std::filesystem;

namespace {

Field sec(std::string key, std::string doc, std::vector<Field> fields, bool optional = true) {
  Field f;
  f.key = std::move(key);
  f.type = Type::Map;
  f.doc = std::move(doc);
  f.fields = std::move(fields);
  f.section = optional;
  return f;
}
Field val(std::string key, Type type, std::string def, std::string unit, std::string doc) {
  Field f;
  f.key = std::move(key);
  f.type = type;
  f.def = std::move(def);
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  f.required = f.def.empty() && type != Type::Path && type != Type::OutPath;
  return f;
}
Field num(std::string key, std::string def, std::string unit, std::string doc) {
  return val(std::move(key), Type::Float, std::move(def), std::move(unit), std::move(doc));
}
Field snapshot_fields() {
  Field f;
  f.key = "snapshot_fields";
  f.type = Type::StringList;
  f.def = "[]";
  f.choices = {"force", "coordination"};
  f.doc =
      "Further grain fields in every snapshot: `force` (the contact force on each grain: "
      "grains, walls and bodies, without gravity; N) and `coordination` (its grain-grain "
      "contacts). In run.h5, run.xmf and the VTK export.";
  return f;
}

Field choice(std::string key, std::vector<std::string> choices, std::string def, std::string doc) {
  Field f = val(std::move(key), Type::Enum, std::move(def), "", std::move(doc));
  f.choices = std::move(choices);
  return f;
}

// A default number as YAML text, shortest form ("2e6", "0.1", "2470").
std::string text(double x) {
  const std::string s = fmt::format("{:g}", x);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  const int ex = std::stoi(s.substr(e + 1));  // "2e+06" -> 6
  return fmt::format("{}e{}", s.substr(0, e), ex);
}
std::string text(const std::array<double, 3>& v) {
  return fmt::format("[{}, {}, {}]", text(v[0]), text(v[1]), text(v[2]));
}
std::string text(const std::array<double, 2>& v) {
  return fmt::format("[{}, {}]", text(v[0]), text(v[1]));
}

// The four coefficients of an RFT force law (rft/rft.hpp holds Table 2's)
// and its rate.
std::vector<Field> law_fields(const rft::ForceLaw& l) {
  // Table 2's are 0.01-2 N and gamma 1.2-9.5; the bounds keep a typo from
  // giving speeds of 1e7 m/s.
  // C_L may be negative (Table 2's is -1.74 N for the body).
  auto coefficient = [](const char* key, double v, double lo) {
    return num(key, text(v), "N", std::string(key) + ".")
        .range(lo, 1e3)
        .because(lo < 0 ? "a force coefficient of a few newtons at most"
                        : "a drag coefficient of a few newtons at most, not negative");
  };
  return {
      coefficient("C_S", l.C_S, 0), coefficient("C_F", l.C_F, 0), coefficient("C_L", l.C_L, -1e3),
      num("gamma", text(l.gamma), "", "gamma.").range(0, 1e3).because("Table 2's gamma is 1.2-9.5"),
      num("rate", "0", "s/m",
          "Rate law: at speed v the force is the law's times (1 + rate v) / (1 + rate "
          "rft.law_speed). 0 is the paper's rate-independent law; our bed's drag gives "
          "about 0.86 s/m for the long faces (1.39 broadside) and 7.1 s/m for the end "
          "caps head-on (docs/drag.md, 'Speed'; docs/rft.md, 'A rate law').")
          .range(0, 100)
          .because("the bed's own rates are 1-7 s/m")};
}

Field build_schema() {
  Field root = sec("", "", {}, false);
  root.fields = {
      choice("kind", {"grains", "bed", "vacuum", "rft", "swim", "drag"}, "",
             "What to simulate. `grains`: grains in the container (given explicitly, "
             "poured, or loaded from a bed file) evolve for `time.duration`. `bed`: pour "
             "grains into the container, settle them and write a bed file. `vacuum`: the "
             "swimmer alone, no medium (builds no grains). `rft`: the swimmer in resistive "
             "force theory (builds no grains and no multibody). `swim`: the swimmer in a "
             "bed loaded with `bed: {file: ...}` (body-grain contacts, coupled stepping). "
             "`drag`: a rigid rod moved along a prescribed path through a bed (no "
             "multibody); see docs/drag.md."),
      val("name", Type::String, "\"\"", "",
          "Run name; empty means the scene file's stem. Used in the default output folder."),
      [] {
        Field f = val("seed", Type::Int, "1", "", "Random seed (grain sizes, pour jitter).");
        f.range(0, 4294967295.0);
        return f;
      }(),
      [] {
        Field f = val("threads", Type::Int, "0", "",
                      "Worker threads; 0 uses OMP_NUM_THREADS or all cores. `--threads` "
                      "overrides.");
        f.range(0, 1024);
        return f;
      }(),
      sec("time", "Time integration.",
          {
              num("duration", "0.1", "s", "Simulated time (kind `grains`).")
                  .range(0, 1e5, true)
                  .because("a paper-scale bed would take years beyond that"),
              val("dt", Type::FloatOrAuto, "auto", "s",
                  "Time step. `auto` resolves the shortest expected contact (at "
                  "`impact_speed`) with `steps_per_contact` steps. An explicit dt that gives "
                  "fewer than `min_steps_per_contact` steps is refused."),
              num("steps_per_contact", "50", "", "Steps per shortest contact used by `dt: auto`.")
                  .range(4, 1e6),
              num("min_steps_per_contact", "10", "",
                  "Refuse a time step that resolves the shortest contact with fewer steps.")
                  .range(2, 1e6),
              num("impact_speed", "1.0", "m/s",
                  "Fastest relative speed expected at a contact; sets the shortest contact "
                  "duration.")
                  .range(0, 100, true)
                  .because("glass beads shatter far below 100 m/s; the Hertz law does not hold"),
              num("neighbour_skin", text(defaults::neighbour_skin), "m",
                  "Verlet skin of the grain neighbour list: pairs closer than their radii plus "
                  "the skin are listed, and the list is rebuilt once a grain has moved half a "
                  "skin. Any skin gives the same physics (no contact is missed); it trades "
                  "listed pairs that do not touch against rebuilds (docs/benchmark.md).")
                  .range(0, 0.1, true)
                  .because("a skin of many grain diameters lists hundreds of pairs per grain"),
          },
          false),
      sec("material", "Contact law (paper eq. 2, Table 1 'Simulation').",
          {
              num("density", text(defaults::density), "kg/m^3", "Grain density.")
                  .range(1, 3e4)
                  .because("solids lie between foams and osmium, 22,600 kg/m^3"),
              num("k", text(defaults::k), "kg s^-2 m^-1/2",
                  "Hertz stiffness k in F_n = k d^1.5 - G_n v_n d^0.5.")
                  .range(1, 1e11)
                  .because("from hydrogel beads to diamond spheres of millimetres"),
              num("G_n", text(defaults::G_n), "kg m^-1/2 s^-1", "Viscoelastic damping G_n.")
                  .range(0, 1e6)
                  .because("far beyond critical damping for any grain k allows"),
              num("mu_pp", text(defaults::mu_pp), "", "Grain-grain sliding friction coefficient.")
                  .range(0, 10),
              num("mu_pw", text(defaults::mu_pw), "",
                  "Grain-wall friction coefficient (the paper gives none; we use mu_pp).")
                  .range(0, 10),
              num("mu_bp", text(defaults::mu_bp), "", "Grain-body friction coefficient.")
                  .range(0, 10),
              num("slip_kappa", text(defaults::slip_kappa), "",
                  "Friction regularisation: below the slip speed at which Coulomb friction "
                  "would reverse the slip within one step, friction acts as a viscous damper "
                  "of rate slip_kappa*m_t/dt (docs/physics.md). The paper law only.")
                  .range(0, 1, true),
              choice("contact_law", {"paper", "hertz_mindlin"}, defaults::contact_law,
                     "`paper`: the paper's eq. 2, Coulomb friction regularised at vanishing "
                     "slip (no memory). `hertz_mindlin`: the same normal force, with a "
                     "tangential spring (Mindlin stiffness from `poisson_ratio`) and dashpot "
                     "capped by Coulomb, so contacts stick below mu F_n, and optional rolling "
                     "resistance (LAMMPS `tangential mindlin`, `rolling sds`); each contact "
                     "keeps its springs' history. See docs/physics.md, 'Contact laws'."),
              num("poisson_ratio", text(defaults::poisson_ratio), "",
                  "hertz_mindlin: Poisson's ratio; sets the tangential stiffness k_t = "
                  "2(1-nu)/(2-nu) dF_n/dd (glass: 0.22).")
                  .range(0, 0.5),
              num("rolling_friction", text(defaults::rolling_friction), "",
                  "hertz_mindlin: rolling friction mu_r, the rolling couple's cap mu_r R* F_n "
                  "(R* the reduced radius); 0 turns rolling resistance off.")
                  .range(0, 1),
          },
          false),
      val("gravity", Type::Vec3, text(defaults::gravity), "m/s^2", "Gravitational acceleration.")
          .range(-1000, 1000)
          .because("up to a centrifuge's 100 g per component"),
      sec("container", "The box holding the grains: floor and four side walls, open top.",
          {
              val("size", Type::Vec3, text(defaults::container), "m",
                  "Inner size (x, y, z); the floor is z = 0, walls at x = 0, Lx and y = 0, "
                  "Ly. z is the height of the side walls, which extend upward without limit.")
                  .range(0, 10, true)
                  .because("a laboratory bed; a larger box holds more grains than any memory"),
          },
          false),
      sec("grains", "Explicit grains (small scenes and tests).",
          {
              val("diameter", Type::FloatList, "[3.0e-3]", "m",
                  "One diameter for all grains, or one per grain.")
                  .range(0, 0.1, true)
                  .because("grains of up to 10 cm"),
              val("positions", Type::Vec3List, "", "m", "Centre of each grain.")
                  .range(-10, 10)
                  .because("within the container's 10 m limit"),
              val("velocities", Type::Vec3List, "[]", "m/s",
                  "Initial velocity of each grain; empty means at rest.")
                  .range(-100, 100)
                  .because("impact speeds beyond 100 m/s break the Hertz law"),
              val("angular_velocities", Type::Vec3List, "[]", "rad/s",
                  "Initial angular velocity of each grain; empty means zero.")
                  .range(-1e5, 1e5)
                  .because("a 3 mm grain spinning faster has a surface speed beyond 100 m/s"),
          }),
      sec("pour", "Pour a bidisperse mix into the container from a loose lattice.",
          {
              val("diameters", Type::FloatList, text(defaults::pour_diameters), "m",
                  "Grain diameters.")
                  .range(0, 0.1, true)
                  .because("grains of up to 10 cm"),
              val("fractions", Type::FloatList, text(defaults::pour_fractions), "",
                  "Number fraction of each diameter; must sum to 1.")
                  .range(0, 1),
              [] {
                Field f = val("count", Type::Int, "0", "",
                              "Number of grains; 0 derives it from `volume_fraction` and the "
                              "container volume up to `target_height`.");
                f.range(0, 1e8);
                return f;
              }(),
              num("volume_fraction", "0.60", "",
                  "Volume fraction used to derive `count` (paper: 0.60).")
                  .range(0.05, 0.74, true),
              num("spacing", text(defaults::pour_spacing), "",
                  "Lattice spacing of the pour, in largest diameters.")
                  .range(1.0, 3.0, true),
              num("jitter", text(defaults::pour_jitter), "",
                  "Random offset of lattice sites, in largest diameters.")
                  .range(0, 0.5),
              num("drop_speed", "0.0", "m/s", "Initial downward speed of poured grains.")
                  .range(0, 100)
                  .because("impact speeds beyond 100 m/s break the Hertz law"),
              val("target_height", Type::FloatOrAuto, "auto", "m",
                  "After settling, grains whose centre is above this height are removed; "
                  "`auto` keeps them all.")
                  .range(0, 10, true)
                  .because("a height within the container's 10 m limit"),
              val("preparation_friction", Type::FloatOrAuto, "auto", "",
                  "Grain-grain and grain-wall friction during the pour (deposition); the "
                  "working law (`material.mu_pp`, `mu_pw`) takes over afterwards. A higher "
                  "friction deposits a looser bed (0.5: interior 0.60 with the paper's mix). "
                  "`auto`: the working friction. See docs/physics.md, 'Preparing a bed at a "
                  "chosen packing'.")
                  .range(0, 10),
              val("target_volume_fraction", Type::FloatOrAuto, "auto", "",
                  "Interior volume fraction to prepare (the bed summary's "
                  "volume_fraction_interior), reached within `target_tolerance`: the bed is "
                  "deposited at `preparation_friction`, then the friction is lowered step by "
                  "step (`anneal_rate`) until the interior reaches the target, then the working "
                  "law "
                  "rests it for `relax_time`. `auto`: whatever the pour gives. A target outside "
                  "the range the working law holds is refused, naming the range.")
                  .range(0.5, 0.66)
                  .because("random packings of spheres lie between loose (0.55) and close "
                           "(0.64) packing"),
              num("target_tolerance", "0.003", "",
                  "How close the rested bed's interior volume fraction must come to "
                  "`target_volume_fraction`.")
                  .range(0, 0.05, true),
              num("anneal_rate", "1.0", "1/s",
                  "With `target_volume_fraction`: how fast the friction is lowered, per second, "
                  "while the bed is still (its interior compacting slower than 0.02 per "
                  "second); while it compacts the friction holds.")
                  .range(0, 1000, true),
              num("settle_speed", "0.01", "m/s",
                  "The bed counts as settled when the fastest grain is slower than this.")
                  .range(0, 10, true),
              num("settle_quantile", "1.0", "",
                  "Settled when this fraction of the grains is slower than settle_speed: 1 "
                  "waits for the fastest grain; 0.999 ignores the few surface grains that "
                  "keep rolling (the law has no rolling resistance).")
                  .range(0.5, 1.0),
              num("settle_time_max", "3.0", "s",
                  "Give up (with an error) if not settled after this much simulated time.")
                  .range(0, 1e3, true)
                  .because("a bed settles in seconds"),
              num("relax_time", "0.05", "s",
                  "Simulated time the working law rests the bed after the pour (after trimming to "
                  "`target_height`, after reaching `target_volume_fraction`).")
                  .range(0, 1e3)
                  .because("a bed settles in seconds"),
          }),
      sec("swimmer",
          "The 60-link sandfish (btMultiBody) driven by the travelling wave y = A sin(2 pi "
          "(x / lambda + f t)); see docs/swimmer.md.",
          {
              choice("body", {"tapered", "uniform"}, "tapered",
                     "Body outline: assets/tapered_body.obj or assets/uniform_body.obj."),
              val("mesh", Type::Path, "", "",
                  "A body mesh file to use instead of `body` (x: tail to snout, y lateral, z "
                  "up; convex cross-sections, symmetric in y and z)."),
              num("scale", "0.001", "", "Mesh units to metres (the shipped meshes are in mm).")
                  .range(0, 100, true),
              [] {
                Field f = val("segments", Type::Int, "60", "", "Number of segments.");
                f.range(2, 1000);
                return f;
              }(),
              num("mass", "0.014", "kg", "Total mass; segment masses scale as width cubed.")
                  .range(1e-6, 1e3)
                  .because("from a milligram larva to a large robot"),
              num("a_over_lambda", text(defaults::a_over_lambda), "",
                  "Wave amplitude over wavelength, A / lambda.")
                  .range(0, 0.5, true)
                  .because("beyond 0.5 neighbouring segments fold onto each other"),
              num("frequency", text(defaults::frequency), "Hz", "Undulation frequency f.")
                  .range(0, 100, true)
                  .because("sandfish undulate at 2-4 Hz; at 100 Hz a cycle lasts 10 ms"),
              num("periods", text(defaults::periods), "", "Wavelengths along the body.")
                  .range(0, 10, true),
              num("incline_deg", "0", "deg",
                  "Tilt of the plane of motion about the world y axis; the forward direction "
                  "points down-slope (the paper's entry angle is 22).")
                  .range(-90, 90),
              num("heading_deg", "0", "deg", "Direction of the wave axis within the plane.")
                  .range(-360, 360),
              val("position", Type::Vec3, "[0, 0, 0]", "m",
                  "World position of the tail tip at t = 0.")
                  .range(-10, 10)
                  .because("within the container's 10 m limit"),
              num("actuation_start", "0", "s",
                  "The body holds its t = 0 shape until this time, then undulates.")
                  .range(0, 1e3),
              choice(
                  "solver", {"mlcp", "mlcp_bullet", "sequential_impulse"}, defaults::solver,
                  "Bullet constraint solver for the 59 joint motors: `mlcp` (Dantzig, exact; "
                  "tracking error ~1e-15 rad), `mlcp_bullet` (the same numbers from Bullet's "
                  "own btMultiBodyJointMotor, at twice the instructions: the reference `mlcp` is "
                  "checked against) or `sequential_impulse` (iterative)."),
              [] {
                Field f =
                    val("solver_iterations", Type::Int, std::to_string(defaults::solver_iterations),
                        "", "Iterations of the sequential-impulse solver.");
                f.range(1, 100000);
                return f;
              }(),
              val("depth", Type::FloatOrAuto, "auto", "m",
                  "Kind `swim`: depth of the body's top surface below the bed surface (paper: "
                  "0.039); `auto` uses position[2] as the height of the body axis.")
                  .range(0, 10, true)
                  .because("within the container's 10 m limit"),
              [] {
                Field f = val("coupling_substeps", Type::Int, "1", "",
                              "Kind `swim`: DEM steps per multibody step. 1 couples every step; "
                              "more steps the multibody with the loads averaged over the "
                              "substeps and moves the segments with their velocities in between "
                              "(cheaper; an approximation).");
                f.range(1, 1000);
                return f;
              }(),
              num("active_margin", "0", "m",
                  "Kind `swim`: integrate only the grains within this distance of the body's "
                  "bounding box (the column above it included); the others are frozen in place "
                  "(docs/physics.md, \"Active region\"). 0 integrates every grain.")
                  .range(0, 10),
              num("max_tracking_error", "0.01", "rad",
                  "Guard: stop the run when a joint is further than this from its prescribed "
                  "angle.")
                  .range(0, 3.15, true)
                  .because("an angle error beyond pi means nothing"),
              [] {
                Field f = val("steps_per_cycle", Type::Int, "2500", "",
                              "Time steps per undulation cycle in a `vacuum` scene (dt = 1 / "
                              "(f steps_per_cycle)) unless time.dt is set.");
                f.range(10, 100000000);
                return f;
              }(),
          }),
      sec("rft", "Resistive force theory (paper eq. 3, Table 2); see docs/rft.md.",
          {
              choice("model", {"3dof", "forward"}, defaults::rft_model,
                     "`forward`: the paper's thrust-drag balance along the wave axis; `3dof`: "
                     "forward force, lateral force and torque balanced at every instant "
                     "(recoil and yaw)."),
              num("depth", text(defaults::rft_depth), "m",
                  "Depth of the body axis below the surface at the body's centre (paper: top "
                  "3.9 cm deep, 1.6 cm tall: 4.7 cm).")
                  .range(0, 10, true)
                  .because("within the container's 10 m limit"),
              [] {
                Field f = val("cycles", Type::Int, std::to_string(defaults::rft_cycles), "",
                              "Undulation cycles (3dof).");
                f.range(1, 1000);
                return f;
              }(),
              [] {
                Field f =
                    val("steps_per_cycle", Type::Int, std::to_string(defaults::rft_steps_per_cycle),
                        "", "Time steps per cycle.");
                f.range(8, 1000000);
                return f;
              }(),
              val("kinematics", Type::Path, "", "",
                  "A swim run's run.h5: instead of swimming, evaluate the RFT forces segment by "
                  "segment along that run's recorded kinematics and compare them with its DEM "
                  "forces (paper Figs. 6-7; docs/rft.md)."),
              num("law_speed", "0.1", "m/s",
                  "The drag speed at which the laws hold as given; a law with a `rate` is "
                  "scaled from there (our drag experiments measure at 0.1 m/s).")
                  .range(0, 10, true)
                  .because("a drag speed of a few cm/s to m/s"),
              sec("body_law", "Body (long-face) coefficients; default Table 2 'body'.",
                  law_fields(rft::kBodyLaw), false),
              sec("head_law", "Head (end-cap) coefficients; default Table 2 'head'.",
                  law_fields(rft::kHeadLaw), false),
          }),
      sec("drag",
          "Kind `drag`: a rigid body (a rod mesh) moved along a prescribed path through "
          "the bed; its grain forces from the body-grain contact layer, split into long "
          "faces and end caps (docs/drag.md).",
          {
              choice("rod", {"square_4cm", "square_10cm", "cylinder_4cm"}, "square_4cm",
                     "Rod mesh: assets/rod_<rod>.obj (1.6 x 1.6 x 4 cm square, 1.6 x 1.6 x 10 "
                     "cm square, 1.6 cm x 4 cm cylinder)."),
              val("mesh", Type::Path, "", "",
                  "A rod mesh file to use instead of `rod` (x along the axis, convex "
                  "cross-sections)."),
              num("scale", "0.001", "", "Mesh units to metres (the shipped meshes are in mm).")
                  .range(0, 100, true),
              num("depth", "0.076", "m",
                  "Depth of the rod's axis below the bed surface (paper: 7.6 cm).")
                  .range(0, 10, true)
                  .because("within the container's 10 m limit"),
              val("position", Type::Vec3, "[0.1, 0.075, 0]", "m",
                  "Start position of the rod's centre (x, y; z is set by `depth`).")
                  .range(-10, 10)
                  .because("within the container's 10 m limit"),
              choice("motion", {"constant", "oscillate", "replay"}, "constant",
                     "`constant`: velocity `speed` at `angle_deg` to the rod's axis; "
                     "`oscillate`: lateral oscillation normal to the axis, y = A sin(2 pi f t); "
                     "`replay`: the recorded motion of some segments of a swim (`kinematics`, "
                     "`first_link`, `last_link`, `replay_from`; docs/drag.md)."),
              num("speed", "0.01", "m/s", "Speed of the constant-velocity motion.")
                  .range(0, 100, true)
                  .because("impact speeds beyond 100 m/s break the Hertz law"),
              num("angle_deg", "90", "deg",
                  "Angle psi between the velocity and the rod's axis (90: broadside, 0: "
                  "along the axis).")
                  .range(-360, 360),
              num("heading_deg", "0", "deg",
                  "Direction of motion in the horizontal plane, from +x (constant); the "
                  "rod's axis is at heading - angle.")
                  .range(-360, 360),
              num("amplitude", "0.0159", "m", "Amplitude A of the oscillation.")
                  .range(0, 10, true)
                  .because("within the container's 10 m limit"),
              num("frequency", "1", "Hz", "Frequency f of the oscillation.").range(0, 100, true),
              num("start_time", "0.02", "s",
                  "Settling time with the rod held before it moves (grains overlapping the "
                  "rod are removed at t = 0).")
                  .range(0, 1e3),
              num("average_from", "0.5", "",
                  "Constant motion and replay: the steady force is averaged from this "
                  "fraction of the run's moving time to its end (skips the start-up "
                  "transient).")
                  .range(0, 0.99),
              val("kinematics", Type::Path, "", "",
                  "Replay: a swim run's run.h5. The rod's axis follows the chord from segment "
                  "`first_link` to `last_link`, its centre their mean position (position, "
                  "depth, speed, angle_deg and heading_deg are not used)."),
              [] {
                Field f = val("first_link", Type::Int, "-10", "",
                              "Replay: the tail-most segment followed (0 the tail; negative "
                              "counts from the snout, -1 the snout).");
                f.range(-100000, 100000);
                return f;
              }(),
              [] {
                Field f = val("last_link", Type::Int, "-1", "",
                              "Replay: the snout-most segment followed (as first_link).");
                f.range(-100000, 100000);
                return f;
              }(),
              num("replay_from", "-1", "s",
                  "Replay: the swim's time at which the rod starts to follow it (at "
                  "start_time); negative: the swim's actuation start.")
                  .range(-1, 1e3),
              num("active_margin", "0.03", "m",
                  "Integrate only grains within this distance of the rod's box (the column "
                  "above included); 0 integrates every grain (docs/physics.md).")
                  .range(0, 10),
          }),
      sec("bed",
          "Start from a prepared bed: a sandfish bed file (written by a `bed` scene), a "
          "LAMMPS data file or a CSV table (docs/interchange.md).",
          {
              val("file", Type::Path, "", "", "The bed file."),
              choice("format", {"auto", "sandfish", "lammps-data", "lammps-dump", "csv"}, "auto",
                     "`sandfish`: HDF5 from a `bed` scene (or a checkpoint); `lammps-data`: a "
                     "LAMMPS data file, atom_style sphere (id type diameter density x y z; "
                     "Velocities id vx vy vz wx wy wz); `lammps-dump`: the last snapshot of a "
                     "LAMMPS custom dump (columns id, x y z or xs ys zs, radius or diameter, "
                     "optionally vx vy vz, omegax omegay omegaz); `csv`: columns x, y, z, "
                     "radius and optionally vx, vy, vz. `auto`: by the file's extension (.h5, "
                     ".data, .dump or .lammpstrj, .csv)."),
              num("length_unit", "1", "m",
                  "Metres per length unit of a LAMMPS or CSV file (0.001 for millimetres); "
                  "velocities are in length units per second.")
                  .range(1e-9, 1e3, true)
                  .because("from nanometres to kilometres"),
          }),
      sec("output", "What to write and how often.",
          {
              val("dir", Type::OutPath, "", "",
                  "Run folder; empty means runs/<name>. `-o DIR` overrides."),
              num("thermo_interval", "0.01", "s", "Interval of the printed thermo table.")
                  .range(0, 1e5, true),
              num("observables_interval", "0.001", "s", "Interval of time series in /observables.")
                  .range(0, 1e5, true),
              num("snapshot_interval", "0", "s",
                  "Interval of grain snapshots (position, velocity, angular velocity, radius, "
                  "id) for ParaView; 0 writes the first and last state only (a `bed` run: the "
                  "finished bed only).")
                  .range(0, 1e5),
              snapshot_fields(),
              num("checkpoint_interval", "120", "s",
                  "Wall-clock seconds between checkpoints of long runs (a kill loses at most "
                  "this much work; a checkpoint of the 181,000-grain paper bed costs 0.32 s "
                  "on 2 cores, 0.3 % of the run); 0 disables.")
                  .range(0, 1e6),
          },
          false),
  };
  return root;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string fmt_num(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", x);
}

std::string range_text(const Field& f) {
  const bool lo = std::isfinite(f.min), hi = std::isfinite(f.max);
  if (lo && hi)
    return fmt::format("{} {} and <= {}", f.min_exclusive ? ">" : ">=", fmt_num(f.min),
                       fmt_num(f.max));
  if (lo) return fmt::format("{} {}", f.min_exclusive ? ">" : ">=", fmt_num(f.min));
  if (hi) return fmt::format("<= {}", fmt_num(f.max));
  return "";
}

std::string expected_text(const Field& f) {
  std::string unit = f.unit.empty() ? "" : " in " + f.unit;
  switch (f.type) {
    case Type::Map:
      return "a section of keys";
    case Type::Float:
      return "a number" + unit;
    case Type::Int:
      return "an integer";
    case Type::Bool:
      return "true or false";
    case Type::String:
      return "a string";
    case Type::Enum:
      return "one of: " + join(f.choices, ", ");
    case Type::Path:
      return "the path of an existing file";
    case Type::OutPath:
      return "a path to write to";
    case Type::Vec3:
      return "a list of three numbers [x, y, z]" + unit;
    case Type::FloatList:
      return "a number or a list of numbers" + unit;
    case Type::Vec3List:
      return "a list of [x, y, z] triples" + unit;
    case Type::FloatOrAuto:
      return "a number" + unit + " or 'auto'";
    case Type::MapList:
      return "a list of sections";
    case Type::AnyMap:
      return "a section of scene keys (dotted) and values";
    case Type::StringList:
      return f.choices.empty() ? "a word or a list of words"
                               : "a list of words from: " + join(f.choices, ", ");
  }
  return "";
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

std::string path_of(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

void check_range(const Field& f, const std::string& path, const Value& v, double x) {
  const bool below = f.min_exclusive ? !(x > f.min) : !(x >= f.min);
  if (below || x > f.max)
    throw SceneError(v.mark, path,
                     fmt::format("must be {}, got {}{}", range_text(f), v.scalar,
                                 f.why.empty() ? "" : " (" + f.why + ")"));
}

Value scalar_like(const Value& v, std::string text) {
  Value out;
  out.kind = Value::Kind::Scalar;
  out.scalar = std::move(text);
  out.mark = v.mark;
  return out;
}

double number(const Field& f, const std::string& path, const Value& v) {
  double x;
  if (!v.is_scalar() || !parse_double(v.scalar, x))
    throw SceneError(v.mark, path,
                     "expected " + expected_text(f) + ", got " +
                         (v.is_scalar() ? "'" + v.scalar + "'"
                                        : std::string("a ") + (v.is_map() ? "map" : "list")));
  check_range(f, path, v, x);
  return x;
}

Value resolve_value(const Field& f, const std::string& path, const Value& v);

Value resolve_map(const Field& f, const std::string& path, const Value& v) {
  if (!v.is_map())
    throw SceneError(v.mark, path.empty() ? "(top level)" : path, "expected a section of keys");
  std::vector<std::string> names;
  for (const auto& c : f.fields) names.push_back(c.key);
  for (size_t i = 0; i < v.map.size(); ++i) {
    const std::string& key = v.map[i].first;
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    const std::string near = nearest(key, names);
    throw SceneError(v.key_marks[i], path_of(path, key),
                     "unknown key" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                         " (valid keys" + (path.empty() ? "" : " in '" + path + "'") + ": " +
                         join(names, ", ") + ")");
  }
  Value out;
  out.kind = Value::Kind::Map;
  out.mark = v.mark;
  for (const auto& c : f.fields) {
    const int i = v.index_of(c.key);
    const std::string cp = path_of(path, c.key);
    if (i >= 0) {
      out.set(c.key, resolve_value(c, cp, v.map[i].second), v.key_marks[i]);
      continue;
    }
    if (c.type == Type::Map) {
      if (c.section) continue;  // absent section: not built
      Value empty;
      empty.kind = Value::Kind::Map;
      empty.mark = v.mark;
      out.set(c.key, resolve_map(c, cp, empty), v.mark);
    } else if (c.required) {
      throw SceneError(v.mark, cp, "required key is missing (expected " + expected_text(c) + ")");
    } else if (!c.def.empty()) {
      Value d = parse_yaml(c.def, "(default)");
      d.mark = v.mark;
      out.set(c.key, resolve_value(c, cp, d), v.mark);
    }
  }
  return out;
}

Value resolve_value(const Field& f, const std::string& path, const Value& v) {
  auto not_list = [&](const char* what) {
    const std::string got = v.is_scalar() ? "'" + v.scalar + "'"
                            : v.is_seq()  ? fmt::format("a list of {}", v.seq.size())
                                          : std::string("a map");
    throw SceneError(v.mark, path, std::string("expected ") + what + ", got " + got);
  };
  switch (f.type) {
    case Type::Map:
      return resolve_map(f, path, v);
    case Type::Float:
      return scalar_like(v, fmt::format("{}", number(f, path, v)));
    case Type::Int: {
      double x = number(f, path, v);
      if (x != std::floor(x))
        throw SceneError(v.mark, path, "expected an integer, got '" + v.scalar + "'");
      return scalar_like(v, fmt::format("{}", static_cast<long long>(x)));
    }
    case Type::Bool: {
      static const std::vector<std::string> t{"true", "True", "yes", "on"},
          fl{"false", "False", "no", "off"};
      if (v.is_scalar() && std::count(t.begin(), t.end(), v.scalar)) return scalar_like(v, "true");
      if (v.is_scalar() && std::count(fl.begin(), fl.end(), v.scalar))
        return scalar_like(v, "false");
      throw SceneError(v.mark, path, "expected true or false");
    }
    case Type::String:
      if (!v.is_scalar()) throw SceneError(v.mark, path, "expected a string");
      return v;
    case Type::Enum: {
      if (!v.is_scalar() ||
          std::find(f.choices.begin(), f.choices.end(), v.scalar) == f.choices.end()) {
        std::string got = v.is_scalar() ? v.scalar : "(not a word)";
        std::string near = v.is_scalar() ? nearest(v.scalar, f.choices) : "";
        throw SceneError(v.mark, path,
                         "expected one of: " + join(f.choices, ", ") + "; got '" + got + "'" +
                             (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
      return v;
    }
    case Type::Path: {
      if (!v.is_scalar() || v.scalar.empty())
        throw SceneError(v.mark, path, "expected the path of a file");
      fs::path p(v.scalar);
      if (p.is_relative() && v.mark.line > 0) p = fs::path(v.mark.file).parent_path() / p;
      if (!fs::exists(p))
        throw SceneError(v.mark, path,
                         "file '" + v.scalar + "' not found (looked for " + p.string() + ")");
      if (!fs::is_regular_file(p))
        throw SceneError(v.mark, path,
                         "'" + v.scalar + "' is not a regular file (" +
                             (fs::is_directory(p) ? "a directory" : "a FIFO, socket or device") +
                             "); name a file");
      return scalar_like(v, fs::absolute(p).lexically_normal().string());
    }
    case Type::OutPath:
      if (!v.is_scalar()) throw SceneError(v.mark, path, "expected a path");
      return v;
    case Type::FloatOrAuto:
      if (v.is_scalar() && v.scalar == "auto") return v;
      return scalar_like(v, fmt::format("{}", number(f, path, v)));
    case Type::Vec3: {
      if (!v.is_seq() || v.seq.size() != 3) not_list("a list of three numbers [x, y, z]");
      Value out = v;
      Field elem = f;
      elem.type = Type::Float;
      for (size_t i = 0; i < 3; ++i)
        out.seq[i] = resolve_value(elem, fmt::format("{}[{}]", path, i), v.seq[i]);
      return out;
    }
    case Type::FloatList: {
      Field elem = f;
      elem.type = Type::Float;
      Value out;
      out.kind = Value::Kind::Seq;
      out.mark = v.mark;
      if (v.is_scalar()) {
        out.seq.push_back(resolve_value(elem, path, v));
        return out;
      }
      if (!v.is_seq()) not_list("a number or a list of numbers");
      for (size_t i = 0; i < v.seq.size(); ++i)
        out.seq.push_back(resolve_value(elem, fmt::format("{}[{}]", path, i), v.seq[i]));
      return out;
    }
    case Type::MapList: {
      if (!v.is_seq()) not_list("a list of sections (each line starting with '- ')");
      Field elem = f;
      elem.type = Type::Map;
      Value out = v;
      for (size_t i = 0; i < v.seq.size(); ++i)
        out.seq[i] = resolve_map(elem, fmt::format("{}[{}]", path, i), v.seq[i]);
      return out;
    }
    case Type::AnyMap:
      if (!v.is_map()) throw SceneError(v.mark, path, "expected " + expected_text(f));
      return v;
    case Type::StringList: {
      Value out;
      out.kind = Value::Kind::Seq;
      out.mark = v.mark;
      Value list = v;
      if (v.is_scalar()) {
        list.kind = Value::Kind::Seq;
        list.seq = {v};
      }
      if (!list.is_seq()) not_list("a word or a list of words");
      for (const auto& c : list.seq) {
        if (!c.is_scalar()) throw SceneError(c.mark, path, "expected a word, got a list or map");
        if (!f.choices.empty() &&
            std::find(f.choices.begin(), f.choices.end(), c.scalar) == f.choices.end()) {
          const std::string near = nearest(c.scalar, f.choices);
          throw SceneError(c.mark, path,
                           "expected words from: " + join(f.choices, ", ") + "; got '" + c.scalar +
                               "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        out.seq.push_back(c);
      }
      return out;
    }
    case Type::Vec3List: {
      if (!v.is_seq()) not_list("a list of [x, y, z] triples");
      Field elem = f;
      elem.type = Type::Vec3;
      Value out = v;
      for (size_t i = 0; i < v.seq.size(); ++i)
        out.seq[i] = resolve_value(elem, fmt::format("{}[{}]", path, i), v.seq[i]);
      return out;
    }
  }
  return v;
}

// The table of a section's plain (non-section) keys.
void markdown_table(const Field& f, std::ostringstream& md) {
  md << "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& g : f.fields) {
    if (g.type == Type::Map || g.type == Type::MapList) continue;
    md << "| `" << g.key << "` | " << expected_text(g) << " | "
       << (g.required      ? "**required**"
           : g.def.empty() ? "—"
                           : "`" + g.def + "`")
       << " | " << (g.unit.empty() ? "—" : g.unit) << " | "
       << (range_text(g).empty() ? "—" : range_text(g)) << (g.why.empty() ? "" : " (" + g.why + ")")
       << " | " << g.doc << " |\n";
  }
}

void markdown_fields(const Field& f, const std::string& path, std::ostringstream& md) {
  for (const auto& c : f.fields) {
    const std::string cp = path_of(path, c.key);
    if (c.type == Type::Map) {
      md << "\n## `" << cp << "`" << (c.section ? " (optional section)" : "") << "\n\n"
         << c.doc << "\n\n";
      markdown_table(c, md);
      markdown_fields(c, cp, md);
    } else if (c.type == Type::MapList) {
      md << "\n## `" << cp << "[]` (a list; each entry has these keys)\n\n" << c.doc << "\n\n";
      markdown_table(c, md);
      markdown_fields(c, cp + "[]", md);
    }
  }
}

}  // namespace

const Field& scene_schema() {
  static const Field schema = build_schema();
  return schema;
}

Value resolve(const Field& schema, const Value& in) { return resolve_value(schema, "", in); }

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  auto dist = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] =
            std::min({prev[j] + 1, cur[j - 1] + 1,
                      prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    size_t d = dist(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string schema_markdown(const Field& schema, const std::string& title,
                            const std::string& intro) {
  std::ostringstream md;
  md << "# " << title << "\n\n" << intro << "\n\n## Top level\n\n";
  markdown_table(schema, md);
  markdown_fields(schema, "", md);
  return md.str();
}

const Field* field_at(const Field& schema, const std::string& dotted) {
  const Field* f = &schema;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (f->type != Type::Map) return nullptr;
    const Field* next = nullptr;
    for (const auto& c : f->fields)
      if (c.key == part) next = &c;
    if (!next) return nullptr;
    f = next;
  }
  return f == &schema ? nullptr : f;
}

namespace {
void absolutize(const Field& f, Value& v) {
  if (f.type == Type::Map && v.is_map()) {
    for (auto& [k, c] : v.map)
      for (const auto& sub : f.fields)
        if (sub.key == k) absolutize(sub, c);
  } else if (f.type == Type::Path && v.is_scalar() && !v.scalar.empty()) {
    fs::path p(v.scalar);
    if (p.is_relative() && v.mark.line > 0) p = fs::path(v.mark.file).parent_path() / p;
    v.scalar = fs::absolute(p).lexically_normal().string();
  }
}
}  // namespace

Value absolute_paths(const Field& schema, Value tree) {
  absolutize(schema, tree);
  return tree;
}

std::string schema_markdown(const Field& schema) {
  std::ostringstream md;
  md << "# Scene file reference\n\n"
     << "Generated from the schema in `src/sandfish/scene/schema.cpp` by "
        "`sandfish schema`; a test fails when this page and the schema disagree.\n"
     << "All values are SI. A key holding degrees ends in `_deg`. A scene may start with "
        "`base: parent.yaml` to deep-merge a parent scene (the child wins; a child value of "
        "`null` removes the parent's entry). `sandfish run --set key.path=value` overrides "
        "any key and passes the same validation.\n\n";
  md << "## Top level\n\n";
  markdown_table(schema, md);
  markdown_fields(schema, "", md);
  return md.str();
}

}  // namespace sandfish::scene
