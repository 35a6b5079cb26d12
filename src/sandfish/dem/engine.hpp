#pragma once
// The DEM engine: Hertzian soft spheres with regularised Coulomb friction in
// an open-top box, integrated with velocity Verlet (the same scheme as
// LAMMPS's fix nve/sphere).
//
// Neighbours: a cell grid plus a Verlet skin. The list is rebuilt only when a
// grain has moved more than half the skin since the last build; at every
// rebuild grains are counting-sorted by cell (x-major), so cells and x-slabs
// are contiguous index ranges. Each pair is stored once (half list: the
// grain's own cell after it, plus the 13 forward cells).
//
// Parallel forces without atomic adds: a pair (i, j) of the half list has j
// in the same x-slab as i or in the next one. Every grain receives its pair
// contributions in the order of two colours, the even slabs' before the odd
// ones': an odd slab runs once the even slabs either side of it have, on the
// thread that completed the second of them, so two slabs that share a grain
// never run at once. Each thread works first through its own contiguous run
// of even slabs, the grains its share of the next sweep moves
// (pair_kernel.cpp). The order is fixed whatever the thread count, so results
// are bit-identical run to run and across thread counts (tests/dem/test_engine).
//
// Speed (docs/benchmark.md): between steps the active grains are moved in
// the packed records the force kernels read, which are then the newer copy
// of their state; grains() copies them back for a reader (sync_soa()). When
// the records are not current (after a rebuild, or a reader's kick) the
// first half-kick's sweep moves the grains in their arrays and writes the
// records from them (streaming stores). finish_step()'s half-kick is
// deferred into the next sweep (apply_pending_kick() applies it first for
// any reader); with AVX-512 the pair kernel loads eight packed records whole and
// transposes them instead of gathering field by field, and adds each
// contact's force and torque to a grain as one vector, with the scalar
// code's roundings (same bits); a build without AVX-512 runs the scalar code.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "sandfish/contact/laws.hpp"
#include "sandfish/defaults.hpp"
#include "sandfish/dem/grains.hpp"
#include "sandfish/state.hpp"

namespace sandfish::dem {

// Which hand-written path of the grain-pair kernel was compiled: "AVX-512",
// "AVX2" (with FMA) or "generic" (neither, e.g. -DSANDFISH_NATIVE=OFF: the
// same arithmetic as plain loops, vectorised only as far as the compiler
// does it for the target).
const char* pair_kernel_isa();

struct EngineParams {
  double density = defaults::density;   // kg/m^3
  double k = defaults::k;               // kg s^-2 m^-1/2
  double G_n = defaults::G_n;           // kg m^-1/2 s^-1
  double mu_pp = defaults::mu_pp;       // grain-grain friction
  double mu_pw = defaults::mu_pw;       // grain-wall friction
  double kappa = defaults::slip_kappa;  // friction regularisation (see contact/hertz.hpp)
  contact::LawKind law = contact::LawKind::Paper;        // contact/laws.hpp
  double poisson = defaults::poisson_ratio;              // hertz_mindlin: tangential stiffness
  double rolling_friction = defaults::rolling_friction;  // hertz_mindlin: mu_r
  double dt = 2e-6;                                      // s
  std::array<double, 3> gravity = defaults::gravity;     // m/s^2
  std::array<double, 3> box = defaults::container;       // container inner size, m
  bool walls = true;                       // floor and side walls; false: free space (tests)
  double skin = defaults::neighbour_skin;  // Verlet skin, m

  // The contact law's material for contacts of friction mu (mu_pp, mu_pw, mu_bp).
  contact::Material material(double mu) const {
    contact::Material m;
    m.kind = law;
    m.k = k;
    m.G_n = G_n;
    m.mu = mu;
    m.kappa = kappa;
    m.dt = dt;
    m.poisson = poisson;
    m.rolling_friction = rolling_friction;
    return m;
  }
};

// Wall-clock seconds spent in each phase of the step loop. The engine times
// its own four; a body's layers time theirs (the body-grain contacts, the
// multibody step with the coupling's pose updates, the run's measurements),
// and the loop times output.
struct PhaseTimes {
  double neighbor = 0, pair = 0, wall = 0, integrate = 0;
  double body = 0, multibody = 0, measure = 0, output = 0;
  double total() const {
    return neighbor + pair + wall + integrate + body + multibody + measure + output;
  }
};

// Whole-bed quantities, computed on demand (not every step).
struct Thermo {
  double kinetic = 0;             // J, translational + rotational
  double rotational = 0;          // J
  double potential = 0;           // J, gravitational, relative to z = 0
  double elastic = 0;             // J, (2/5) k d^{5/2} summed over contacts (last force pass)
  double max_speed = 0;           // m/s
  double max_overlap = 0;         // overlap over pair mean diameter, largest contact
  std::size_t contacts = 0;       // grain-grain contacts
  std::size_t wall_contacts = 0;  // grain-wall contacts
  std::array<double, 3> momentum{0, 0, 0};          // kg m/s
  std::array<double, 3> angular_momentum{0, 0, 0};  // kg m^2/s about the origin
};

// The medium's energy account (docs/physics.md, "Energy balance"), running
// sums since the engine was made. Over any interval
//   input_work = change of (kinetic + potential + elastic energy)
//                + dissipated - exchanged
// up to the integrator's error, which is what the summaries report.
struct Ledger {
  double kinetic = 0, potential = 0;  // J, grains (kinetic includes rotation)
  double elastic = 0;                 // J, grain-grain, grain-wall and external contacts
  double dissipated = 0;              // J, damping and friction, all contacts
  double input_work = 0;              // J, work of external contact layers on the medium
  // J, energy added by active-region changes (negative: frozen grains'
  // kinetic energy and the elastic energy of contacts no longer evaluated).
  double exchanged = 0;
  double energy() const { return kinetic + potential + elastic; }
};

// Force and torque on one grain, one cache line.
struct alignas(64) Wrench {
  double f[3];  // N
  double t[3];  // N m
};
static_assert(offsetof(Wrench, t) == 3 * sizeof(double),
              "the pair kernel updates f and t as one vector");

// An axis-aligned box, m.
struct Region {
  std::array<double, 3> lo, hi;
};

// The engine's interface, which the run layer (run/grain_run.cpp, the
// loop) and other contact layers (contact/body_layer.cpp) use, and which
// another backend (LAMMPS, a GPU) would implement:
//   stepping    step(), or begin_step() / compute_forces() / finish_step()
//               with add_wrench() and add_external_contacts() in between
//   the grains  grains(), grains_mutable() + invalidate(), grain_mass(),
//               max_radius(), grains_in_box(), for_each_contact()
//   region      set_active_region(), active_region(), active_count()
//   measuring   thermo(), ledger(), time(), steps(), rebuilds(), times()
//   checkpoints save_state() / restore_state(), set_clock()
// The implementation is split by concern: engine.cpp (construction, thermo,
// account, state), neighbours.cpp, active_region.cpp, integrator.cpp,
// pair_kernel.cpp, walls.cpp.
class Engine {
 public:
  Engine(const EngineParams& params, Grains grains);

  // One velocity-Verlet step: begin_step(), compute_forces(), finish_step().
  void step();
  // First half-kick and drift; rebuilds neighbours if needed. Where the
  // records hold every grain's state, the next force pass does them instead,
  // slab by slab (sweep_due_), and rebuilds after them if needed; a read of
  // the grains before that pass has them done first.
  void begin_step();
  // Grain-grain, grain-wall and gravity forces into `wrench` (overwrites).
  void compute_forces();
  // The same, with `alongside` run by one thread of the pair kernel's team
  // while the others start on the grain pairs (it joins them when done). The
  // task must not touch the engine; what it throws is rethrown after the
  // force pass. Its wall time is returned, and the pair phase's time is the
  // pass's less the task's, so that the phases still add up to the loop.
  double compute_forces(const std::function<void()>& alongside);
  // Second half-kick (deferred to the next begin_step() or the next read of
  // the grains); advances time.
  void finish_step();
  // Lets the next force pass also do the next step's sweep (both half-kicks
  // and the drift), each slab's grains as soon as their forces are complete,
  // while their records are in cache (pair_kernel.cpp): the same operations
  // in the same order, so the same bits. Only without an active region or a
  // task alongside. From that pass until the next begin_step() the grains are
  // between two steps (preswept()), and reading them is a logic error: the
  // caller asks only when nothing will read them before the next step (the
  // run loop: run/loop.cpp). Used once, by the next force pass.
  void presweep_next() { presweep_next_ = true; }
  bool preswept() const { return preswept_; }

  // Both apply a deferred half-kick first (finish_step()), so the velocities
  // are those of time().
  const Grains& grains() const {
    apply_pending_kick();
    return g_;
  }
  Grains& grains_mutable() {
    apply_pending_kick();
    rec_valid_ = false;  // the caller may change the grains: repack from them
    return g_;
  }
  const EngineParams& params() const { return p_; }
  // Grain-grain and grain-wall friction from the next force pass on (bed
  // preparation deposits and anneals at other frictions than the working law's).
  void set_friction(double mu_pp, double mu_pw) {
    p_.mu_pp = mu_pp;
    p_.mu_pw = mu_pw;
  }
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  void set_clock(double time, std::uint64_t steps) {
    time_ = time;
    steps_ = steps;
  }
  std::uint64_t rebuilds() const { return rebuilds_; }
  const PhaseTimes& times() const { return times_; }
  PhaseTimes& times_mutable() { return times_; }
  Thermo thermo() const;
  // The largest overlap of the last force pass (over the pair's mean
  // diameter), without a thermo pass: O(slabs), cheap enough for every step.
  double last_max_overlap() const {
    double o = wall_overlap_;
    for (const double x : slab_overlap_) o = std::max(o, x);
    return o;
  }
  // Call fn(i, j, f, l) for every grain-grain contact of the current state:
  // f is the force on i, l = x_i - x_j (serial; for measurements).
  template <typename F>
  void for_each_contact(F&& fn) {
    for_each_contact_impl(fn);
  }
  // Indices of the grains whose centre lies in the box [lo, hi] (broad phase
  // for other contact layers, through the neighbour grid; no O(N) scan).
  // Rebuilds the grid first when it is out of date; while grid_current(),
  // it only reads, and several threads may call it at once.
  void grains_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                     std::vector<std::uint32_t>& out);
  // The neighbour grid matches the grains (true after compute_forces() until
  // the grains are invalidated).
  bool grid_current() const { return !dirty_; }
  double max_radius() const { return r_max_; }
  // Grains changed from outside (added, removed, moved): rebuild before next force pass.
  void invalidate();

  // Active region (docs/physics.md, "Active region"). At every neighbour
  // rebuild the grains whose centre lies outside `r` are frozen: their
  // velocity and spin are set to zero and they are not integrated; they still
  // push on active grains. Pairs of two frozen grains are not evaluated, so a
  // step costs in proportion to the active grains. nullopt: every grain is
  // active. Takes effect at the next rebuild (call every step as the region
  // moves; a rebuild follows within half a skin of motion).
  void set_active_region(const std::optional<Region>& r);
  const std::optional<Region>& active_region() const { return region_; }
  // Active grains at the last rebuild (all when no region is set).
  std::size_t active_count() const { return region_ ? active_idx_.size() : g_.size(); }

  // Another contact layer (a body) adds its force (N) and torque (N m) on
  // grain i between compute_forces() and finish_step(); i indexes grains().
  void add_wrench(std::uint32_t i, const double f[3], const double t[3]) {
    Wrench& w = wrench[i];
    for (int d = 0; d < 3; ++d) {
      w.f[d] += f[d];
      w.t[d] += t[d];
    }
  }
  double grain_mass(std::uint32_t i) const { return mass[i]; }  // kg
  std::uint32_t grain_id(std::uint32_t i) const { return g_.id[i]; }

  // The packed records the force pass reads: grain i's centre and radius, and
  // its velocity, mass and spin. From compute_forces() to finish_step() they
  // hold the grains' current state; between steps the sweep moves the active
  // grains in them only, and grains() copies them back when read. A contact
  // layer that runs every step reads them, not grains(), to spare that copy.
  struct alignas(32) Sphere {
    double x, y, z, r;
  };
  struct alignas(64) Motion {
    double vx, vy, vz, m, wx, wy, wz;
  };
  const Sphere& sphere(std::uint32_t i) const { return sph_[i]; }
  const Motion& motion(std::uint32_t i) const { return mot_[i]; }
  // Force and torque on grain i from the last force pass and the layers'.
  const Wrench& wrench_on(std::uint32_t i) const { return wrench[i]; }

  // An external contact layer (a body) reports its contacts of this force
  // pass: the power it delivers to the medium (W), the power its contacts
  // dissipate (W) and their elastic energy (J). Call after compute_forces();
  // finish_step() integrates the powers over the step.
  void add_external_contacts(double power_in, double dissipation, double elastic);
  // Energy account of the current state (O(N)); from a thermo of the
  // current state when the caller has one.
  Ledger ledger(const Thermo& t) const;
  Ledger ledger() const { return ledger(thermo()); }

  // The evolving state beyond grains() (checkpoints): the clock, the
  // neighbour list's reference positions and region, the last force pass's
  // wrenches and sums, the energy account. An engine made from the
  // checkpoint's grains (in the order grains() had) and given this state
  // continues bit for bit: the neighbour list is rebuilt at the positions of
  // its last build, which reproduces it and the grains' order exactly.
  void save_state(StateMap& s) const;
  void restore_state(const StateMap& s);

 private:
  // Per-grain force and torque of the last force pass (plus other layers').
  // With an active region it is kept only for active grains and their
  // frozen neighbours.
  std::vector<Wrench> wrench;
  // Per-grain mass and inverse moment of inertia (kept in grain order).
  std::vector<double> mass, inv_mass, inv_inertia;

  void rebuild();
  // Throws InstabilityError naming the first grain that is not finite, has
  // left the container (walls, floor, or above height_limit_), or moves more
  // than a fifth of the smallest radius per step (at every rebuild, which
  // fast motion brings on within a few steps).
  void check_grains() const;
  void for_each_contact_impl(
      const std::function<void(std::uint32_t, std::uint32_t, const double*, const double*)>& fn);
  void refresh_mass();
  void pack();
  void apply_pending_kick() const;  // applies a deferred second half-kick
  void pack_one(std::int64_t i);    // packed copies of grain i, its wrench set to gravity
  void mark_active();
  void half_kick(std::int64_t i, double h);  // v += h F/m, w += h T/I for grain i
  // Squared displacement of grain i since the last rebuild, at (x, y, z); HUGE_VAL if not finite.
  double moved2(std::int64_t i, double x, double y, double z) const;
  // Whether grain i lies in region b (mark_active()'s test).
  bool in_region(const Region& b, std::size_t i) const;
  // Per grain, whether mark_active() will change its flag (1) or not (0).
  std::vector<std::uint8_t> activity_changes() const;
  // The energy an active-region rebuild can move in or out of the account,
  // at the current positions: the kinetic and wall energy of the active
  // grains among the changed ones, and the elastic energy of the listed
  // pairs with a changed grain. Every other term is the same before and
  // after the rebuild (a rebuild moves no grain and changes no other flag),
  // so it is left out. Summed over fixed blocks of grains on the threads.
  double tracked_energy(const std::uint8_t* changed) const;
  // The grain pairs, with `alongside` (or null) run by one thread of the
  // team; it must not throw (compute_forces(alongside) wraps it).
  // Each slab's wall contacts once its pairs are done (walls_of()); with
  // presweep, then also the next step's sweep of it (presweep_next()).
  // With sweep_first (sweep_due_), each even slab 2 k first does this step's
  // sweep of slabs 2 k and 2 k + 1 (begin_step() left it to the pass).
  void pair_forces(const std::function<void()>* alongside, bool presweep, bool sweep_first);
  int pass_threads() const;  // the threads the pair pass runs on (1 below kParallelMin grains)
  template <typename Law>
  void pair_forces_with(const Law& law, const Law& wall_law, const std::function<void()>* alongside,
                        bool presweep, bool sweep_first);
  // begin_step()'s sweep of the active grains in the records (or of every
  // grain): with kick_pending_, the deferred half-kick first; then the check
  // for a rebuild. The sweep a pass did not do (sweep_due_) when something
  // reads the grains first.
  void sweep_now();
  void run_due_sweep() const;
  // The sweep can move the grains in the records: the list is current and
  // the records are every grain's (with rec_valid_, their current state).
  bool sweep_in_records() const { return !dirty_ && !full_pack_ && sph_.size() == g_.size(); }
  // The wall contacts of near-wall grain near_wall_[q] into its wrench and
  // wall_sums_[q]; the sums of every near-wall grain, in list order.
  template <typename Law>
  void wall_one(const Law& law, std::int64_t q);
  // wall_one() for near_wall_[q0 .. q1 - 1], a block of grains at a time.
  template <typename Law>
  void walls_of(const Law& law, std::uint32_t q0, std::uint32_t q1);
  void sum_walls();
  // The sweep in the records of grains q0 .. q1 - 1 (or idx[q0] ..
  // idx[q1 - 1]): the deferred half-kick if pending, this step's half-kick,
  // the drift, the wrench set to the weight; returns their largest squared
  // displacement since the last rebuild (moved2()).
  double sweep_records(std::int64_t q0, std::int64_t q1, bool pending,
                       const std::uint32_t* idx = nullptr);
  // Contact history (laws with memory, contact/laws.hpp): per list entry and
  // per near-wall grain and wall (5 q + w), as committed by the last step
  // (hist_) and as this force pass leaves it (hist_next_); finish_step()
  // commits. A rebuild carries the committed history to the new list by grain
  // ids (carry_from_list() / carry_to_list()).
  bool has_history() const { return p_.law == contact::LawKind::HertzMindlin; }
  // The committed history of touching contacts by grain id: per pair
  // (lo id, hi id, 7 values seen from the lo-id grain) and per wall contact
  // (id, wall, 7 values).
  struct Carried {
    std::vector<double> pairs, walls;
  };
  Carried carry_from_list() const;
  void carry_to_list(const Carried& c);
  std::vector<contact::History> hist_, hist_next_, wall_hist_, wall_hist_next_;
  std::optional<Carried> carry_pending_;  // from a checkpoint, for the next rebuild

  EngineParams p_;
  Grains g_;
  double time_ = 0;
  std::uint64_t steps_ = 0, rebuilds_ = 0;
  bool dirty_ = true;          // neighbour list out of date
  bool regrained_ = true;      // grains added, removed or moved since the last rebuild
  bool forces_valid_ = false;  // wrench holds F(t) of the current state
  PhaseTimes times_;
  // The packed records read by the force kernels (one or two cache lines per
  // grain instead of eleven arrays). The sweep of begin_step() moves the
  // active grains in them when they hold the current state of every grain
  // (rec_valid_); g_ then lags for the active grains (soa_stale_) until a
  // reader's sync_soa() copies them back.
  std::vector<Sphere> sph_;
  std::vector<Motion> mot_;
  mutable bool rec_valid_ = false;  // sph_ and mot_ hold every grain's current state
  mutable bool soa_stale_ = false;  // the active grains' x, v, w in g_ lag the records
  void sync_soa() const;            // copies them back (applied before any reader of g_)
  void refuse_if_preswept() const;  // a read or a force pass while preswept(): std::logic_error
  // Neighbour data.
  std::vector<double> x0_, y0_, z0_;                    // positions at last build
  std::vector<std::uint32_t> nbr_start_, nbr_;          // CSR half list
  std::vector<std::uint32_t> owner_;                    // first grain of each list entry
  std::vector<std::vector<std::uint32_t>> list_part_;   // rebuild(): each thread's partners
  std::vector<std::array<std::uint32_t, 3>> cell_xyz_;  // rebuild(): each grain's cell
  std::vector<std::uint32_t> near_wall_;  // grains within a skin of a wall at the last build
  // The cell grid of the last rebuild (grains are sorted by cell).
  std::array<double, 3> grid_lo_{0, 0, 0};
  std::array<int, 3> grid_nc_{1, 1, 1};
  double grid_cell_ = 1;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> slab_start_;  // grain index range of each x-slab
  double r_max_ = 0, r_min_ = 0;           // largest and smallest radius (refresh_mass)
  // Above this height a grain has left through the open top: ten times the
  // container's height or the highest grain when the grains were set
  // (construction, invalidate()), whichever is higher.
  double height_limit_ = 0;
  // Active region: per grain 1 = integrated (all 1 without a region), the
  // active grains, and the frozen grains that share a pair with one.
  std::optional<Region> region_;
  std::optional<Region> build_region_;  // the region of the last rebuild
  bool region_at_build_ = false;        // the last rebuild had a region
  std::vector<std::uint8_t> active_;
  std::vector<std::uint32_t> active_idx_, halo_;
  bool full_pack_ = true;      // frozen grains' packed copies are stale
  bool kick_pending_ = false;  // finish_step()'s half-kick not yet applied
  bool packed_ = false;        // begin_step() packed the moving grains: pack() only clears the halo
  // begin_step() left its sweep to the force pass (pair_forces' sweep_first),
  // with the deferred half-kick if sweep_pending_; a reader before that pass
  // has it done first (run_due_sweep()).
  mutable bool sweep_due_ = false;
  bool sweep_pending_ = false;
  std::vector<std::uint32_t>
      active_slab_;             // slab s's active grains: active_idx_[active_slab_[s] ..)
  bool presweep_next_ = false;  // presweep_next() asked for the next force pass
  bool preswept_ = false;       // the last force pass did the next step's sweep
  double presweep_maxd2_ = 0;   // and its grains' largest squared displacement (moved2())
  // Per slab, in a pass that sweeps: its grains' largest moved2(), and the
  // time of its wall contacts and of its sweep (for the phases).
  std::vector<double> slab_maxd2_, slab_wall_s_, slab_sweep_s_;
  std::vector<std::uint32_t> wall_slab_;  // slab s's near-wall grains: near_wall_[wall_slab_[s] ..)
  // Per-slab sums from the last force pass (summed in slab order: deterministic).
  std::vector<double> slab_elastic_, slab_overlap_, slab_dissipation_;
  std::vector<std::size_t> slab_contacts_;
  double wall_elastic_ = 0, wall_overlap_ = 0, wall_dissipation_ = 0;
  struct WallSums {
    double elastic, overlap, dissipation;
    std::size_t contacts;
  };
  std::vector<WallSums> wall_sums_;  // per near-wall grain, this force pass
  // External contacts of the last force pass, and the running sums.
  double ext_power_ = 0, ext_dissipation_ = 0, ext_elastic_ = 0;
  double dissipated_ = 0, input_work_ = 0, exchanged_ = 0;
  std::size_t wall_contacts_ = 0;
};

}  // namespace sandfish::dem
