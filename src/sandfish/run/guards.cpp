#include "sandfish/run/guards.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sandfish/run/ledger.hpp"

namespace sandfish::run {

std::optional<Guards::Failure> Guards::check(const dem::Engine& e, const dem::Thermo& th) {
  if (auto f = state_guards(e, th)) return f;
  if (auto f = energy_guards(e, th)) return f;
  last_good_ = e.grains();
  last_good_time_ = e.time();
  last_good_step_ = e.steps();
  return std::nullopt;
}

std::optional<Guards::Failure> Guards::state_guards(const dem::Engine& e,
                                                    const dem::Thermo& th) const {
  const auto& g = e.grains();
  if (!std::isfinite(th.kinetic) || !std::isfinite(th.potential)) {
    size_t bad = 0;
    for (size_t i = 0; i < g.size(); ++i)
      if (!std::isfinite(g.x[i] + g.y[i] + g.z[i] + g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] +
                         g.vz[i] * g.vz[i])) {
        bad = i;
        break;
      }
    return Failure{"non-finite state",
                   fmt::format("grain {} has a non-finite position, velocity or kinetic energy: a "
                               "time step too large for the contact stiffness, or an extreme "
                               "initial speed; lower time.dt or use dt: auto, and check the "
                               "initial velocities",
                               g.id[bad])};
  }
  const auto& L = e.params().box;
  if (e.params().walls)
    for (size_t i = 0; i < g.size(); ++i) {
      const double r = g.r[i];
      if (g.x[i] < -r || g.x[i] > L[0] + r || g.y[i] < -r || g.y[i] > L[1] + r || g.z[i] < -r)
        return Failure{
            "grain left the container",
            fmt::format("grain {} left the container through a wall (at [{:.4g}, {:.4g}, {:.4g}] "
                        "m, velocity [{:.3g}, {:.3g}, {:.3g}] m/s): it crossed the wall within a "
                        "few steps, so the time step is far too large for its speed; raise "
                        "time.impact_speed to at least its speed or lower time.dt",
                        g.id[i], g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i])};
    }
  if (th.max_overlap > kMaxOverlap)
    return Failure{"overlap",
                   fmt::format("a contact overlaps by {:.1f}% of the grains' mean diameter, beyond "
                               "the {:.0f}% the Hertz law is meant for: impacts are faster than "
                               "time.impact_speed = {:g} m/s or the stiffness is too low; raise "
                               "impact_speed (smaller dt) or k",
                               100 * th.max_overlap, 100 * kMaxOverlap, s_.time.impact_speed)};
  return std::nullopt;
}

std::optional<Guards::Failure> Guards::energy_guards(const dem::Engine& e, const dem::Thermo& th) {
  // The law only dissipates, so with no work input the total energy may not
  // rise by more than 1% of the largest kinetic + elastic energy seen.
  const double E = th.kinetic + th.potential + th.elastic;
  scale_ = std::max(scale_, th.kinetic + th.elastic);
  e_min_ = std::min(e_min_, E);
  if (!base_ && E - e_min_ > 0.01 * scale_ + 1e-15)
    return Failure{
        "energy growth",
        fmt::format("the total energy rose by {:.3g} J since its minimum ({:.1f}% of the motion's "
                    "energy scale {:.3g} J) with no work put in: the integration is unstable; "
                    "lower time.dt or raise time.steps_per_contact",
                    E - e_min_, 100 * (E - e_min_) / scale_, scale_)};
  // With a body working on the grains: the grains may not gain more than its
  // work less their dissipation (the account's first-order error runs this
  // way, 0.2-2 % at 25-50 steps per contact: bound 10 %).
  if (base_) {
    const MediumBalance b = medium_balance(*base_, e.ledger(th));
    const double created = -b.misfit();
    const double scale = std::max({std::abs(b.input_work), std::abs(b.dissipated), scale_});
    if (created > 0.1 * scale + 1e-15)
      return Failure{"energy growth",
                     fmt::format("the grains gained {:.3g} J more than the body's work on them "
                                 "less their dissipation ({:.1f}% of the energy scale {:.3g} J): "
                                 "the integration is unstable; lower time.dt or raise "
                                 "time.steps_per_contact",
                                 created, 100 * created / scale, scale)};
  }
  return std::nullopt;
}

void Guards::save(StateMap& s) const {
  std::vector<double> v{max_overlap_, scale_, e_min_, base_ ? 1.0 : 0.0};
  if (base_)
    for (double x : {base_->kinetic, base_->potential, base_->elastic, base_->dissipated,
                     base_->input_work, base_->exchanged})
      v.push_back(x);
  s.put("guards", std::move(v));
}

void Guards::restore(const StateMap& s) {
  const auto& v = s.vec("guards");
  if (v.size() != 4 && v.size() != 10) throw IoError("checkpoint: state 'guards' is malformed");
  max_overlap_ = v[0], scale_ = v[1], e_min_ = v[2];
  if (v[3] != 0) base_ = dem::Ledger{v[4], v[5], v[6], v[7], v[8], v[9]};
}

}  // namespace sandfish::run
