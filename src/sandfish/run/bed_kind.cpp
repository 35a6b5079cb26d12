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

// The friction the pour deposits at (pour.preparation_friction).
double preparation_friction(const scene::Scene& s) {
  const auto& p = *s.pour;
  if (p.preparation_friction) return *p.preparation_friction;
  return s.material.mu_pp;
}

// The interior volume fraction of the current state (no force pass).
double interior_phi(const dem::Engine& e, double rmin) {
  return dem::interior_fill(e.grains(), e.params().box, 2 * rmin).volume_fraction;
}

// The anneal's results (also for a run resumed in the rest).
void anneal_results(Loop& loop, json& bed) {
  const StateMap& ks = loop.kind_state();
  bed["volume_fraction_deposited"] = ks.get("bed.phi_deposited");
  const auto& end = ks.vec("bed.anneal_end", 3);
  bed["anneal_end_friction"] = end[0];
  bed["anneal_end_time_s"] = end[1];
  bed["volume_fraction_annealed"] = end[2];
}

// Phase 2 (with pour.target_volume_fraction): lower the friction, grain-grain
// and grain-wall alike, from the preparation friction towards 0 until the
// interior reaches the target. The bed compacts as contacts at the Coulomb
// limit slip. The anneal is quasi-static: the friction falls (at
// pour.anneal_rate) only while the bed is still, its interior compacting
// slower than kStill over the last kRateWindow checks, so the target is met
// by a bed at rest and not overshot by one still flowing. The working law then
// takes over; rest() shows whether it holds the packing.
void anneal(RunContext& ctx, Loop& loop, dem::Engine& e, json& bed) {
  const auto& p = *ctx.s.pour;
  const double target = *p.target_volume_fraction, mu0 = preparation_friction(ctx.s);
  const double rmin = smallest_radius(ctx.s);
  StateMap& ks = loop.kind_state();
  constexpr double kCheckInterval = 1e-3;  // s
  constexpr int kRateWindow = 5;           // checks
  constexpr double kStill = 0.02;          // 1/s, d(phi)/dt
  loop.set_phase("anneal");
  double phi = interior_phi(e, rmin);
  if (!ks.has("bed.phi_deposited")) {
    ks.put("bed.phi_deposited", phi);
    ks.put("bed.friction", mu0);
  }
  const double deposited = ks.get("bed.phi_deposited");
  bed["volume_fraction_deposited"] = deposited;
  const SourceMark mark = ctx.s.resolved.at_path("pour.target_volume_fraction")->mark;
  if (deposited > target + p.target_tolerance) {
    loop.abandon("the deposit is denser than the target");
    throw SceneError(
        mark, "pour.target_volume_fraction",
        fmt::format("the bed deposited at pour.preparation_friction = {:g} is already denser "
                    "(interior {:.4f}) than the target {:g}, and annealing only compacts: raise "
                    "pour.preparation_friction to deposit a looser bed (0.5 deposits the paper's "
                    "mix at about 0.60), or choose a target of at least {:.4f}",
                    mu0, deposited, target, deposited));
  }
  std::optional<double> resumed = loop.take_resumed_target();
  double mu = ks.get("bed.friction");
  // The last checks' phi, checkpointed: a resumed anneal decides as the
  // uninterrupted one does.
  std::vector<double> recent =
      ks.has("bed.anneal_recent") ? ks.vec("bed.anneal_recent") : std::vector<double>{phi};
  for (;;) {
    if (!resumed) {  // a resumed check interval first runs to its end
      if (phi >= target) break;
      const bool still =
          recent.size() > kRateWindow && std::abs(phi - recent[recent.size() - 1 - kRateWindow]) <
                                             kStill * kRateWindow * kCheckInterval;
      if (still && mu == 0) {
        loop.abandon("target volume fraction not reached");
        throw SceneError(
            mark, "pour.target_volume_fraction",
            fmt::format("{:g} is denser than annealing reaches: with the friction lowered to 0 "
                        "the interior compacted from {:.4f} to {:.4f} and stopped; choose a "
                        "target between {:.4f} and {:.4f}",
                        target, deposited, phi, deposited, phi));
      }
      if (e.time() >= p.settle_time_max) {
        loop.checkpoint();
        loop.abandon("target volume fraction not reached in time");
        throw InstabilityError(fmt::format(
            "the anneal towards pour.target_volume_fraction = {:g} had reached {:.4f} (friction "
            "{:.3g}) at pour.settle_time_max = {:g} s; raise settle_time_max or anneal_rate, "
            "then continue from {}/checkpoint.h5 with --resume",
            target, phi, mu, p.settle_time_max, ctx.dir));
      }
      if (still) {
        mu = std::max(0.0, mu - p.anneal_rate * kCheckInterval);
        e.set_friction(mu, mu);
        ks.put("bed.friction", mu);
      }
    }
    loop.run_until(resumed.value_or(e.time() + kCheckInterval));
    resumed.reset();
    phi = interior_phi(e, rmin);
    recent.push_back(phi);
    if (recent.size() > kRateWindow + 1) recent.erase(recent.begin());
    ks.put("bed.anneal_recent", recent);
  }
  ctx.con.line(fmt::format(
      "Annealed: interior volume fraction {:.4f} (deposited at {:.4f}) at friction {:.4g}, t = "
      "{:.4g} s",
      phi, ks.get("bed.phi_deposited"), mu, e.time()));
  ks.put("bed.anneal_end", std::vector<double>{mu, e.time(), phi});
  anneal_results(loop, bed);
}

// The last phase: the working law rests the bed for pour.relax_time; the
// interior volume fraction is logged every kRestLog of it (creep).
void rest(RunContext& ctx, Loop& loop, dem::Engine& e, json& bed) {
  constexpr double kRestLog = 0.05;  // s
  StateMap& ks = loop.kind_state();
  if (!ks.has("bed.rest_end")) {
    ks.put("bed.rest_end", e.time() + ctx.s.pour->relax_time);
    ks.put("bed.rest_log", std::vector<double>{e.time(), interior_phi(e, smallest_radius(ctx.s))});
  }
  const double end = ks.get("bed.rest_end");
  std::optional<double> resumed = loop.take_resumed_target();
  while (resumed || e.time() < end - 0.5 * e.params().dt) {
    loop.run_until(resumed.value_or(std::min(end, e.time() + kRestLog)));
    resumed.reset();
    std::vector<double> log = ks.vec("bed.rest_log");
    log.push_back(e.time());
    log.push_back(interior_phi(e, smallest_radius(ctx.s)));
    ks.put("bed.rest_log", log);
  }
  const auto& log = ks.vec("bed.rest_log");
  json t = json::array(), phi = json::array();
  for (size_t k = 0; k + 1 < log.size(); k += 2) {
    t.push_back(log[k]);
    phi.push_back(log[k + 1]);
  }
  bed["rest_time_s"] = t;
  bed["rest_volume_fraction"] = phi;
  if (log.size() >= 4) {
    const double dt = log[log.size() - 2] - log[0];
    ctx.con.line(fmt::format("Rest: interior volume fraction {:.4f} -> {:.4f} over {:.3g} s",
                             log[1], log.back(), dt));
  }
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
  b["mean_normal_force_n"] = st.mean_normal_force;
  b["force_pdf_bin"] = st.force_bin;
  b["force_pdf"] = st.force_pdf;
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

void write_bed_file(RunContext& ctx, const dem::Engine& e, const char* name = "bed.h5") {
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
  io::write_grain_file(ctx.dir + "/" + name, f);
  ctx.con.line(fmt::format("Bed file written to {}/{}", ctx.dir, name));
}

}  // namespace

void prepare_bed(RunContext& ctx, Loop& loop, dem::Engine& e, const std::string& resume_phase,
                 json& summary) {
  const auto& p = *ctx.s.pour;
  const auto& m = ctx.s.material;
  StateMap& ks = loop.kind_state();
  loop.enable_snapshots(false);  // a bed's snapshot is the finished bed
  const double mu_prep = preparation_friction(ctx.s);
  const bool annealing = p.target_volume_fraction.has_value();
  summary["bed"]["preparation_friction"] = mu_prep;
  if (resume_phase.empty() || resume_phase == "pour") {
    e.set_friction(mu_prep, mu_prep == m.mu_pp ? m.mu_pw : mu_prep);
    pour_and_settle(ctx, loop, e, summary["bed"]);
    if (p.target_height) {
      trim(ctx, e, *p.target_height, summary["bed"]);
      ks.put("bed.removed_grains", summary["bed"]["removed_grains"].get<double>());
      loop.account().reset(e);
    }
  } else {
    pour_results(loop, summary["bed"]);
  }
  if (annealing && resume_phase != "relax") {
    if (resume_phase == "anneal") e.set_friction(ks.get("bed.friction"), ks.get("bed.friction"));
    anneal(ctx, loop, e, summary["bed"]);
  } else if (annealing) {
    anneal_results(loop, summary["bed"]);
  }
  e.set_friction(m.mu_pp, m.mu_pw);  // the working law from here on
  loop.set_phase("relax");
  rest(ctx, loop, e, summary["bed"]);
  measure(ctx, e, smallest_radius(ctx.s), summary["bed"]);
  if (annealing) {
    // Every sample of the rest must lie within the tolerance: a bed that
    // drifts out and back has not been held.
    const double target = *p.target_volume_fraction;
    summary["bed"]["target_volume_fraction"] = target;
    double worst = 0;
    for (const auto& x : summary["bed"]["rest_volume_fraction"])
      worst = std::max(worst, std::abs(x.get<double>() - target));
    if (worst > p.target_tolerance) {
      write_bed_file(ctx, e, "bed-off-target.h5");
      loop.abandon("the working law did not hold the target packing");
      throw SceneError(
          ctx.s.resolved.at_path("pour.target_volume_fraction")->mark,
          "pour.target_volume_fraction",
          fmt::format(
              "the working law (mu_pp = {:g}) did not hold {:g} +- {:g}: annealed to {:.4f} at "
              "friction {:.3g}, the interior reached {:.4f} in the {:g} s rest (the rested bed, "
              "not usable as bed.h5, is in {}/bed-off-target.h5). This law holds targets from "
              "about the packing the anneal reaches at friction mu_pp up to its frictionless "
              "limit (docs/physics.md, 'Preparing a bed at a chosen packing'): choose a denser "
              "target, or a law that holds looser beds (hertz_mindlin)",
              m.mu_pp, target, p.target_tolerance,
              summary["bed"]["volume_fraction_annealed"].get<double>(),
              summary["bed"]["anneal_end_friction"].get<double>(),
              summary["bed"]["volume_fraction_interior"].get<double>(), p.relax_time, ctx.dir));
    }
  }
  write_bed_file(ctx, e);
}

}  // namespace sandfish::run
