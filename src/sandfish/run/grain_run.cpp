#include "sandfish/run/grain_run.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "sandfish/dem/engine.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/host.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/run/bed_kind.hpp"
#include "sandfish/run/drag_kind.hpp"
#include "sandfish/run/ledger.hpp"
#include "sandfish/run/loop.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/run/swim_kind.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The engine's starting point: the scene's grains, or a checkpoint's.
struct Start {
  dem::Grains grains;
  TimeStep ts;
  dem::EngineParams params;
  std::string phase;  // "" for a fresh run, else the checkpoint's phase
  double time = 0;
  std::uint64_t step = 0;
  // A whole-state checkpoint (format 2): the run continues bit for bit.
  std::optional<StateMap> state;
};

void resume_from_checkpoint(RunContext& ctx, Start& st) {
  const std::string ckpt = ctx.dir + "/checkpoint.h5";
  std::optional<io::GrainFile> file = checkpoint_to_resume(ctx);
  if (!file) return;
  io::GrainFile& f = *file;
  const bool whole = f.whole_state();
  if (!whole && (ctx.s.kind == "swim" || ctx.s.kind == "drag"))
    throw UsageError(ckpt +
                     " holds the grains only (the last state that passed the guards, or "
                     "an older version's checkpoint): a " +
                     ctx.s.kind +
                     " run resumes from a whole-state checkpoint only; run without --resume");
  st.grains = std::move(f.grains);
  st.phase = f.phase;
  st.time = f.time;
  st.step = f.step;
  ctx.con.line(fmt::format("Resuming from {} at step {} (t = {:.6g} s, phase {}{})", ckpt, f.step,
                           f.time, f.phase, whole ? "" : "; grains only, not bit for bit"));
  if (whole) {
    st.state = std::move(f.state);
    return;
  }
  const std::string old = ctx.dir + "/run.h5.partial";
  std::error_code ec;
  if (fs::exists(old))
    fs::rename(old, fmt::format("{}/run.before-step-{}.h5.partial", ctx.dir, f.step), ec);
}

Start set_up(RunContext& ctx) {
  const scene::Scene& s = ctx.s;
  Start st;
  std::array<double, 3> box{};
  st.grains = initial_grains(s, box);
  st.ts = choose_time_step(s, smallest_radius(s));
  st.params = engine_params(s, st.ts.dt);
  st.params.box = box;
  ctx.con.line(fmt::format(
      "{} grains; dt = {:.4g} s ({}), {:.1f} steps per shortest contact ({:.4g} s at {:g} m/s)",
      st.grains.size(), st.ts.dt, st.ts.automatic ? "auto" : "set", st.ts.steps_per_contact,
      st.ts.contact_time, s.time.impact_speed));
  resume_from_checkpoint(ctx, st);
  return st;
}

// The body the kind moves through the grains (none for grains and bed).
std::unique_ptr<Body> make_body(RunContext& ctx, dem::Engine& e, const StateMap* restore) {
  if (ctx.s.kind == "swim") return std::make_unique<SwimCoupling>(ctx.s, e, ctx.con, restore);
  if (ctx.s.kind == "drag") return std::make_unique<DragRod>(ctx.s, e, ctx.con, restore);
  return nullptr;
}

json phase_json(const dem::PhaseTimes& t) {
  return {{"neighbor", t.neighbor},   {"pair", t.pair},    {"wall", t.wall},
          {"integrate", t.integrate}, {"body", t.body},    {"multibody", t.multibody},
          {"measure", t.measure},     {"output", t.output}};
}

void closing_lines(Console& con, const dem::Engine& e, double loop, int threads,
                   std::uint64_t steps) {
  const double n = static_cast<double>(e.grains().size());
  const double ps = loop > 0 ? n * steps / loop : 0;
  con.line(fmt::format("Loop time of {:.4g} s on {} threads for {} steps with {} grains", loop,
                       threads, steps, e.grains().size()));
  if (e.active_region())
    con.line(fmt::format(
        "Active region: {} of {} grains integrated at the end (grain-steps below count every "
        "grain)",
        e.active_count(), e.grains().size()));
  con.line(fmt::format(
      "Performance: {:.4g} steps/s, {:.4g} grain-steps/s, {:.4g} ns/grain-step, {} neighbour "
      "rebuilds",
      loop > 0 ? steps / loop : 0.0, ps, ps > 0 ? 1e9 / ps : 0.0, e.rebuilds()));
  const auto& t = e.times();
  const double total = std::max(1e-12, t.total());
  con.line("Phase       time (s)   %total");
  auto row = [&](const char* name, double v) {
    con.line(fmt::format("{:<10} {:>9.4g}  {:>6.2f}", name, v, 100 * v / total));
  };
  row("Neighbour", t.neighbor);
  row("Pair", t.pair);
  row("Wall", t.wall);
  row("Integrate", t.integrate);
  if (t.body > 0 || t.multibody > 0) {
    row("Body", t.body);
    row("Multibody", t.multibody);
  }
  if (t.measure > 0) row("Measure", t.measure);
  row("Output", t.output);
}

// What every run with grains reports: time step, performance, error
// indicators, the final state.
void common_summary(RunContext& ctx, const dem::Engine& e, const Loop& loop, const TimeStep& ts,
                    json& summary) {
  const double loop_s = loop.loop_seconds();
  const std::uint64_t steps = loop.loop_steps();
  const dem::Thermo th = e.thermo();
  const double n = static_cast<double>(e.grains().size());
  summary["grains"] = e.grains().size();
  summary["active_grains_at_end"] = e.active_count();
  summary["time"] = {{"dt_s", ts.dt},
                     {"dt_auto", ts.automatic},
                     {"shortest_contact_s", ts.contact_time},
                     {"steps", e.steps()},
                     {"simulated_s", e.time()}};
  summary["performance"] = {
      {"wall_s", wall_seconds() - ctx.wall0},
      {"loop_s", loop_s},
      {"threads", ctx.threads},
      {"steps_per_s", loop_s > 0 ? steps / loop_s : 0},
      {"grain_steps_per_s", loop_s > 0 ? n * steps / loop_s : 0},
      {"ns_per_grain_step", steps > 0 && n > 0 ? 1e9 * loop_s / (n * steps) : 0},
      {"neighbor_rebuilds", e.rebuilds()},
      {"checkpoints", loop.checkpoints()},
      {"checkpoint_s", loop.checkpoint_seconds()},
      {"phases_s", phase_json(e.times())},
      {"cpu", host_cpu()},
      {"logical_cpus", host_logical_cpus()},
      {"pair_kernel", dem::pair_kernel_isa()}};
  summary["error"] = {{"max_overlap_over_diameter", loop.max_overlap()},
                      {"steps_per_contact", ts.steps_per_contact},
                      {"energy_balance_residual", summary["energy"]["residual"]},
                      {"guards_fired", json::array()}};
  summary["final"] = {{"kinetic_energy_J", th.kinetic},
                      {"potential_energy_J", th.potential},
                      {"elastic_energy_J", th.elastic},
                      {"max_speed_m_s", th.max_speed},
                      {"contacts", th.contacts}};
}

}  // namespace

RunResult run_with_grains(RunContext& ctx) {
  const scene::Scene& s = ctx.s;
  Start st = set_up(ctx);
  if (s.bed) ctx.container = st.params.box;  // the bed file's container, in the outputs
  dem::Engine engine(st.params, std::move(st.grains));
  engine.set_clock(st.time, st.step);
  const StateMap* restore = st.state ? &*st.state : nullptr;
  const std::unique_ptr<Body> body = make_body(ctx, engine, restore);
  if (restore) engine.restore_state(*restore);  // after the body: it sets the region anew
  const std::unique_ptr<io::H5mdFile> h5 =
      results_file(ctx, st.state ? std::optional<std::uint64_t>(st.step) : std::nullopt);
  const bool bed = s.kind == "bed";
  Loop loop(s, ctx.con, *h5, ctx.dir, &engine, body.get(), st.ts.dt,
            bed ? s.pour->settle_time_max : s.time.duration);
  loop.interrupt_after(ctx.opt.interrupt_after_step);
  loop.set_author(ctx.author());
  if (restore) {
    loop.restore(*restore);
  } else {
    // The force pass of the initial state: its elastic energy is part of the
    // first observation (a bed loaded from its file holds it from step 0),
    // and the first half-kick needs it anyway.
    loop.first_force_pass();
    // The medium's energy account from here (after a bed's trim: from
    // there; a grains-only resume: since the resume).
    loop.account().reset(engine);
  }
  loop.start(st.phase.empty(), !bed);
  json summary = summary_header(ctx);
  if (bed) {
    prepare_bed(ctx, loop, engine, st.phase, summary);
  } else {
    // The body puts work in: guard the account.
    if (body) loop.set_work_input(loop.account().from);
    loop.run_until(s.time.duration);
  }
  const Account& account = loop.account();
  summary["energy"] = medium_balance(account.from, engine.ledger()).json();
  summary["energy"]["from_time_s"] = account.from_time;
  loop.finish();
  closing_lines(ctx.con, engine, loop.loop_seconds(), ctx.threads, loop.loop_steps());
  common_summary(ctx, engine, loop, st.ts, summary);
  if (body) body->summarize(summary, ctx.con);
  return write_results(ctx, *h5, summary, loop.snapshot_times(), loop.snapshot_grains());
}

}  // namespace sandfish::run
