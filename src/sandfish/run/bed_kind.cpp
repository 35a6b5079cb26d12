#include "sandfish/run/bed_kind.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sandfish/dem/bed.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/run/setup.hpp"

namespace sandfish::run {
using nlohmann::json;

namespace {

// Fraction of the grains slower than `speed`.
double slow_fraction(const dem::Engine& e, double speed) {
  const auto& g = e.grains();
  if (g.size() == 0) return 1;
  std::size_t slow = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    slow += (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i] < speed * speed) ? 1 : 0;
  return static_cast<double>(slow) / g.size();
}

// Phase 1: pour and settle. Grains start at rest on the lattice, so "settled"
// is only tested after they could have fallen to the floor.
void pour_and_settle(RunContext& ctx, Loop& loop, dem::Engine& e, json& bed) {
  const auto& p = *ctx.s.pour;
  StateMap& ks = loop.kind_state();
  if (!ks.has("bed.fall_time")) {
    const auto& gv = ctx.s.gravity;
    double ztop = 0;
    for (double z : e.grains().z) ztop = std::max(ztop, z);
    const double g = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
    ks.put("bed.fall_time", g > 0 ? std::sqrt(2 * ztop / g) : 0);
  }
  const double t_fall = ks.get("bed.fall_time");
  constexpr double kCheckInterval = 1e-3;  // s
  loop.set_phase("pour");
  std::optional<double> target = loop.take_resumed_target();  // a resumed check interval
  for (bool settled = false; !settled; target.reset()) {
    if (!target && e.time() >= p.settle_time_max) {
      loop.checkpoint();
      loop.abandon("bed did not settle");
      throw InstabilityError(fmt::format(
          "the bed did not settle within pour.settle_time_max = {:g} s (fastest grain {:.3g} "
          "m/s, threshold pour.settle_speed = {:g} m/s for a fraction pour.settle_quantile = "
          "{:g}); raise settle_time_max or settle_speed, or lower settle_quantile, then "
          "continue from {}/checkpoint.h5 with --resume",
          p.settle_time_max, e.thermo().max_speed, p.settle_speed, p.settle_quantile, ctx.dir));
    }
    loop.run_until(target.value_or(e.time() + kCheckInterval));
    settled = e.time() > t_fall + 0.02 && slow_fraction(e, p.settle_speed) >= p.settle_quantile;
  }
  ctx.con.line(fmt::format(
      "Settled at t = {:.4g} s ({:.4g} of the grains below {:g} m/s; fastest {:.3g} m/s)", e.time(),
      slow_fraction(e, p.settle_speed), p.settle_speed, e.thermo().max_speed));
  bed["settle_time_s"] = e.time();
  ks.put("bed.settle_time", e.time());
}

// Phase 2: remove the grains above the target height.
void trim(RunContext& ctx, dem::Engine& e, double height, json& bed) {
  const auto& gr = e.grains();
  std::vector<char> keep(gr.size());
  size_t removed = 0;
  for (size_t i = 0; i < gr.size(); ++i) {
    keep[i] = gr.z[i] <= height;
    removed += keep[i] ? 0 : 1;
  }
  auto& kept = e.grains_mutable();
  kept.filter(keep);
  kept.renumber();  // snapshots index grains by id
  e.invalidate();
  ctx.con.line(fmt::format("Removed {} grains above {:g} m", removed, height));
  bed["removed_grains"] = removed;
  e.compute_forces();  // the trimmed bed's elastic energy
}

// The pour's results, for a run resumed in the relax phase.
void pour_results(Loop& loop, json& bed) {
  StateMap& ks = loop.kind_state();
  if (ks.has("bed.settle_time")) bed["settle_time_s"] = ks.get("bed.settle_time");
  if (ks.has("bed.removed_grains"))
    bed["removed_grains"] = static_cast<std::size_t>(ks.get("bed.removed_grains"));
}

// Creep: mean vertical velocity of the top layer (four smallest radii).
double surface_creep(const dem::Engine& e, double surface, double rmin) {
  const auto& gr = e.grains();
  double creep = 0;
  size_t ntop = 0;
  for (size_t i = 0; i < gr.size(); ++i)
    if (gr.z[i] > surface - 4 * rmin) {
      creep += gr.vz[i];
      ++ntop;
    }
  return ntop ? creep / ntop : 0;
}

// The settled bed's statistics into `b`, and their console lines.
void measure(RunContext& ctx, dem::Engine& e, double rmin, json& b) {
  const dem::BedStats st = dem::measure_bed(e, 2 * rmin);
  const double creep = surface_creep(e, st.surface_height, rmin);
  const dem::Thermo th = e.thermo();
  b["grains"] = e.grains().size();
  b["surface_height_m"] = st.surface_height;
  b["volume_fraction_interior"] = st.volume_fraction;
  b["volume_fraction_global"] = st.fill.global;
  b["volume_fraction_container"] = st.fill.container;
  b["surface_height_p99_m"] = st.fill.surface99;
  b["coordination"] = st.coordination;
  b["coordination_nonrattler"] = st.coordination_nonrattler;
  b["max_speed_m_s"] = th.max_speed;
  b["surface_creep_m_s"] = creep;
  b["fraction_below_settle_speed"] = slow_fraction(e, ctx.s.pour->settle_speed);
  b["depth_m"] = st.depth;
  b["pressure_pa"] = st.pressure;
  b["sigma_zz_pa"] = st.sigma_zz;
  b["volume_fraction_profile"] = st.phi_profile;
  ctx.con.line(fmt::format(
      "Bed: {} grains, surface at {:.4g} m, interior volume fraction {:.4f}, coordination "
      "{:.3f} ({:.3f} without rattlers), surface creep {:.3g} m/s",
      e.grains().size(), st.surface_height, st.volume_fraction, st.coordination,
      st.coordination_nonrattler, creep));
  ctx.con.line(fmt::format(
      "  whole-bed fill {:.4f} (all grain volume below the 99th-percentile surface, {:.4g} m), "
      "{:.4f} of the container (the paper's 'initial volume fraction')",
      st.fill.global, st.fill.surface99, st.fill.container));
  for (size_t k = 0; k < st.depth.size(); k += std::max<size_t>(1, st.depth.size() / 8))
    ctx.con.line(
        fmt::format("  depth {:7.4f} m  pressure {:8.2f} Pa  sigma_zz {:8.2f} Pa  phi {:.3f}",
                    st.depth[k], st.pressure[k], st.sigma_zz[k], st.phi_profile[k]));
}

void write_bed_file(RunContext& ctx, const dem::Engine& e) {
  io::GrainFile f;
  f.grains = e.grains();
  f.time = e.time();
  f.step = e.steps();
  f.phase = "bed";
  f.format = io::kBedFormat;
  f.container = e.params().box;
  f.density = e.params().density;
  f.scene_yaml = ctx.s.resolved_yaml;
  f.author = ctx.author();
  io::write_grain_file(ctx.dir + "/bed.h5", f);
  ctx.con.line("Bed file written to " + ctx.dir + "/bed.h5");
}

}  // namespace

void prepare_bed(RunContext& ctx, Loop& loop, dem::Engine& e, const std::string& resume_phase,
                 json& summary) {
  const auto& p = *ctx.s.pour;
  loop.enable_snapshots(false);  // a bed's snapshot is the finished bed
  if (resume_phase.empty() || resume_phase == "pour") {
    pour_and_settle(ctx, loop, e, summary["bed"]);
    if (p.target_height) {
      trim(ctx, e, *p.target_height, summary["bed"]);
      loop.kind_state().put("bed.removed_grains", summary["bed"]["removed_grains"].get<double>());
      loop.account().reset(e);
    }
  } else {
    pour_results(loop, summary["bed"]);
  }
  loop.set_phase("relax");
  loop.run_until(loop.take_resumed_target().value_or(e.time() + p.relax_time));
  measure(ctx, e, smallest_radius(ctx.s), summary["bed"]);
  write_bed_file(ctx, e);
}

}  // namespace sandfish::run
