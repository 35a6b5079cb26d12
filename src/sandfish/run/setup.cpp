#include "sandfish/run/setup.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sandfish/body/mesh.hpp"
#include "sandfish/contact/hertz.hpp"
#include "sandfish/dem/bed.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/io/interchange.hpp"

namespace sandfish::run {

namespace {

// The step must be a finite positive number, and the run must take at
// least one and at most kMaxSteps of it (a paper-scale swim takes 4e5, the
// paper bed 1e6).
constexpr double kMaxSteps = 1e9;

TimeStep checked(const scene::Scene& s, TimeStep ts) {
  const SourceMark mark = s.resolved.at_path("kind")->mark;
  const std::string drives =
      ts.automatic ? (s.kind == "rft"      ? "swimmer.frequency and rft.steps_per_cycle"
                      : s.kind == "vacuum" ? "swimmer.frequency and swimmer.steps_per_cycle"
                                           : "material.k, material.density and time.impact_speed")
                   : "time.dt";
  if (!(ts.dt > 0) || !std::isfinite(ts.dt))
    throw SceneError(ts.automatic ? mark : s.time.dt_mark, ts.automatic ? "" : "time.dt",
                     fmt::format("the time step is {:g} s, not a finite positive number; it "
                                 "follows from {}: give physically meaningful values",
                                 ts.dt, drives));
  double end = s.time.duration;
  std::string end_key = "time.duration";
  if (s.kind == "bed") end = s.pour->settle_time_max, end_key = "pour.settle_time_max";
  if (s.kind == "rft") end = s.rft->cycles / s.swimmer->frequency, end_key = "rft.cycles";
  const double steps = end / ts.dt;
  if (steps < 1)
    throw SceneError(mark, "",
                     fmt::format("the time step {:.3g} s is longer than the whole run ({} = {:g} "
                                 "s): it follows from {}; give physically meaningful values",
                                 ts.dt, end_key, end, drives));
  if (!(steps <= kMaxSteps))
    throw SceneError(mark, "",
                     fmt::format("the run would take {:.3g} steps of {:.3g} s to reach {} = {:g} "
                                 "s, more than the {:g} this build runs; shorten {} or raise the "
                                 "time step ({})",
                                 steps, ts.dt, end_key, end, kMaxSteps, end_key, drives));
  return ts;
}

}  // namespace

TimeStep choose_time_step(const scene::Scene& s, double r) {
  return checked(s, choose_unchecked(s, r));
}

TimeStep choose_unchecked(const scene::Scene& s, double r) {
  TimeStep ts;
  if (s.kind == "rft") {  // quasi-static: steps per cycle
    ts.dt = 1.0 / (s.swimmer->frequency * s.rft->steps_per_cycle);
    return ts;
  }
  if (s.kind == "vacuum") {  // no contacts: the gait sets the step
    ts.automatic = !s.time.dt;
    ts.dt = s.time.dt.value_or(1.0 / (s.swimmer->frequency * s.swimmer->steps_per_cycle));
    return ts;
  }
  const double m = s.material.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  ts.contact_time = contact::hertz_contact_time(0.5 * m, s.material.k, s.time.impact_speed);
  if (s.time.dt) {
    ts.automatic = false;
    ts.dt = *s.time.dt;
    ts.steps_per_contact = ts.contact_time / ts.dt;
    if (ts.steps_per_contact < s.time.min_steps_per_contact) {
      const double safe = ts.contact_time / s.time.min_steps_per_contact;
      throw SceneError(
          s.time.dt_mark, "time.dt",
          fmt::format("dt = {:.3g} s resolves the shortest contact ({:.3g} s: two {:.3g} mm grains "
                      "at {:g} m/s, k = {:g}) with only {:.2g} steps, fewer than "
                      "min_steps_per_contact = {:g}; use dt <= {:.3g} s, or dt: auto ({:.3g} s)",
                      ts.dt, ts.contact_time, 2e3 * r, s.time.impact_speed, s.material.k,
                      ts.steps_per_contact, s.time.min_steps_per_contact, safe,
                      ts.contact_time / s.time.steps_per_contact));
    }
  } else {
    ts.dt = ts.contact_time / s.time.steps_per_contact;
    ts.steps_per_contact = s.time.steps_per_contact;
  }
  return ts;
}

body::SegmentedBody swimmer_body(const scene::Scene& s) {
  const auto& w = *s.swimmer;
  return body::segment_body(body::load_mesh(w.mesh, w.scale, 0.01, 1.0), w.segments, w.mass);
}

swimmer::SwimmerConfig swimmer_config(const scene::Scene& s, double dt) {
  const auto& w = *s.swimmer;
  swimmer::SwimmerConfig c;
  c.body = swimmer_body(s);
  c.gait = {w.a_over_lambda, w.frequency, w.periods};
  c.dt = dt;
  c.gravity = s.gravity;
  c.incline_deg = w.incline_deg;
  c.heading_deg = w.heading_deg;
  c.origin = w.position;
  c.actuation_start = w.actuation_start;
  c.solver = w.solver;
  c.solver_iterations = w.solver_iterations;
  return c;
}

double smallest_radius(const scene::Scene& s) {
  std::vector<double> d;
  if (s.grains) d = s.grains->diameter;
  if (s.pour) d = s.pour->diameters;
  if (s.bed) {
    if (s.bed->format == "sandfish") {
      io::Handle f = io::open_file(s.bed->file);
      io::Handle g = io::open_group(f, "/grains");
      for (double r : io::read_doubles(g, "radius")) d.push_back(2 * r);
    } else {
      for (double r : load_bed(s).grains.r) d.push_back(2 * r);
    }
  }
  if (d.empty()) return 1.5e-3;
  return 0.5 * *std::min_element(d.begin(), d.end());
}

dem::EngineParams engine_params(const scene::Scene& s, double dt) {
  dem::EngineParams p;
  p.density = s.material.density;
  p.k = s.material.k;
  p.G_n = s.material.G_n;
  p.mu_pp = s.material.mu_pp;
  p.mu_pw = s.material.mu_pw;
  p.kappa = s.material.slip_kappa;
  p.law = s.material.contact_law == "hertz_mindlin" ? contact::LawKind::HertzMindlin
                                                    : contact::LawKind::Paper;
  p.poisson = s.material.poisson_ratio;
  p.rolling_friction = s.material.rolling_friction;
  p.dt = dt;
  p.skin = s.time.neighbour_skin;
  p.gravity = s.gravity;
  p.box = s.container;
  return p;
}

io::GrainFile load_bed(const scene::Scene& s) {
  const auto& b = *s.bed;
  if (b.format == "lammps-data")
    return io::read_lammps_data(b.file, b.length_unit, s.container, s.material.density);
  if (b.format == "csv")
    return io::read_csv_grains(b.file, b.length_unit, s.container, s.material.density);
  if (b.format == "lammps-dump")
    return io::read_lammps_dump(b.file, b.length_unit, s.container, s.material.density);
  return io::read_grain_file(b.file);
}

GrainCount expected_grains(const scene::Scene& s) {
  if (s.grains) return {static_cast<double>(s.grains->positions.size()), "grains.positions"};
  if (s.bed) {
    if (s.bed->format != "sandfish")
      return {static_cast<double>(io::count_grains(s.bed->file, s.bed->format)), "bed.file"};
    io::Handle f = io::open_file(s.bed->file);
    io::Handle g = io::open_group(f, "/grains");
    const auto d = io::dataset_dims(g, "radius");
    return {d.empty() ? 0.0 : static_cast<double>(d[0]), "bed.file"};
  }
  if (s.pour) {
    const auto& c = *s.pour;
    if (c.count > 0) return {static_cast<double>(c.count), "pour.count"};
    dem::PourSpec spec;
    spec.diameters = c.diameters;
    spec.fractions = c.fractions;
    return {dem::grains_to_fill(spec, s.container[0] * s.container[1],
                                c.target_height.value_or(s.container[2]), c.volume_fraction),
            "container.size"};
  }
  return {0, ""};
}

double memory_estimate(const scene::Scene& s, double n) {
  // Per grain: the state, packed copies, wrenches, masses, neighbour list
  // (about 7 entries) and the copies the guards and checkpoints keep; the
  // Hertz-Mindlin law adds two 64-byte histories per list entry.
  const double per_grain = s.material.contact_law == "hertz_mindlin" ? 2100 : 1100;
  return 64e6 + per_grain * n;
}

void check_memory(const scene::Scene& s, double max_bytes) {
  if (s.kind == "vacuum" || s.kind == "rft") return;
  if (max_bytes <= 0)
    max_bytes = 0.75 * static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                static_cast<double>(sysconf(_SC_PAGE_SIZE));
  const GrainCount c = expected_grains(s);
  const double need = memory_estimate(s, c.n);
  if (need <= max_bytes) return;
  const scene::Value* v = s.resolved.at_path(c.key);
  throw SceneError(v ? v->mark : SourceMark{s.source, 0, 0}, c.key,
                   fmt::format("{:.3g} grains would take about {:.3g} GB, more than the {:.3g} GB "
                               "allowed (--max-memory, default three quarters of this machine's "
                               "memory); use fewer grains ({})",
                               c.n, need * 1e-9, max_bytes * 1e-9,
                               c.key == "container.size"
                                   ? "a smaller container or pour.target_height, or set pour.count"
                                   : "a smaller " + c.key));
}

namespace {
// Grains the scene gives that cannot start a run: two (nearly) at one place,
// or a grain wider than the container.
void check_start(const scene::Scene& s, const dem::Grains& g, const std::array<double, 3>& box) {
  double r_max = 0;
  for (const double r : g.r) r_max = std::max(r_max, r);
  for (int d = 0; d < 3; ++d)
    if (box[d] < 2 * r_max) {
      const scene::Value* v = s.resolved.at_path("container.size");
      throw SceneError(v ? v->mark : SourceMark{s.source, 0, 0}, "container.size",
                       fmt::format("side {} is {:.4g} m, narrower than the largest grain ({:.4g} "
                                   "m across); make the container larger than the grains",
                                   "xyz"[d], box[d], 2 * r_max));
    }
  if (!s.grains) return;
  const dem::WorstPair w = dem::worst_overlap(g);
  if (w.overlap > io::kMaxFileOverlap)
    throw SceneError(
        s.resolved.at_path("grains.positions")->mark, "grains.positions",
        fmt::format("grains {} and {} overlap by {:.1f}% of their summed radii (at "
                    "most {:.0f}%: the Hertz law's range); {}",
                    w.a, w.b, 100 * w.overlap, 100 * io::kMaxFileOverlap,
                    w.overlap > 0.999 ? "they sit at one position" : "move them apart"));
}
dem::Grains grains_of(const scene::Scene& s, std::array<double, 3>& container);
}  // namespace

dem::Grains initial_grains(const scene::Scene& s, std::array<double, 3>& container) {
  dem::Grains g = grains_of(s, container);
  check_start(s, g, container);
  return g;
}

namespace {
dem::Grains grains_of(const scene::Scene& s, std::array<double, 3>& container) {
  container = s.container;
  if (s.grains) {
    const auto& c = *s.grains;
    dem::Grains g;
    for (size_t i = 0; i < c.positions.size(); ++i) {
      const double d = c.diameter.size() == 1 ? c.diameter[0] : c.diameter[i];
      g.add(c.positions[i][0], c.positions[i][1], c.positions[i][2], 0.5 * d);
      if (!c.velocities.empty()) {
        g.vx[i] = c.velocities[i][0];
        g.vy[i] = c.velocities[i][1];
        g.vz[i] = c.velocities[i][2];
      }
      if (!c.angular_velocities.empty()) {
        g.wx[i] = c.angular_velocities[i][0];
        g.wy[i] = c.angular_velocities[i][1];
        g.wz[i] = c.angular_velocities[i][2];
      }
    }
    return g;
  }
  if (s.pour) {
    const auto& c = *s.pour;
    dem::PourSpec spec;
    spec.diameters = c.diameters;
    spec.fractions = c.fractions;
    spec.spacing = c.spacing;
    spec.jitter = c.jitter;
    spec.drop_speed = c.drop_speed;
    spec.seed = s.seed;
    spec.count = c.count > 0
                     ? c.count
                     : dem::grains_for(spec, s.container[0] * s.container[1],
                                       c.target_height.value_or(s.container[2]), c.volume_fraction);
    return dem::pour_lattice(spec, s.container);
  }
  if (s.bed) {
    io::GrainFile f = load_bed(s);
    // The bed settled under its own density: another one would start it
    // out of equilibrium (and its mass would not be the file's).
    if (std::abs(f.density - s.material.density) > 1e-9 * f.density)
      throw SceneError(s.resolved.at_path("material.density")->mark, "material.density",
                       fmt::format("{} kg/m^3, but the bed file {} was made with {} kg/m^3; set "
                                   "material.density: {} or make a bed with this density",
                                   s.material.density, s.bed->file, f.density, f.density));
    container = f.container;
    dem::Grains g = std::move(f.grains);
    for (size_t i = 0; i < g.size(); ++i) g.id[i] = static_cast<std::uint32_t>(i);
    return g;
  }
  return {};
}
}  // namespace

}  // namespace sandfish::run
