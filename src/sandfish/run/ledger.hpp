#pragma once
// Energy balance of the medium between two states of the engine's energy
// account (dem::Ledger; docs/physics.md, "Energy balance").
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "sandfish/dem/engine.hpp"

namespace sandfish::run {

// The account's terms between two states, J.
struct MediumBalance {
  double input_work = 0, energy_change = 0, dissipated = 0, exchanged = 0;
  // input work - (energy change + dissipation - region exchange): zero up to
  // the integrator's error; negative when the grains gained energy unpaid.
  double misfit() const { return input_work - energy_change - dissipated + exchanged; }
  // The misfit over the largest of the terms.
  double residual() const {
    const double scale = std::max(
        {std::abs(input_work), std::abs(dissipated), std::abs(energy_change), std::abs(exchanged)});
    return scale > 0 ? misfit() / scale : 0.0;
  }
  nlohmann::json json() const {
    return {{"input_work_j", input_work},
            {"medium_energy_change_j", energy_change},
            {"dissipated_j", dissipated},
            {"region_exchange_j", exchanged},
            {"residual", residual()}};
  }
};

inline MediumBalance medium_balance(const dem::Ledger& a, const dem::Ledger& b) {
  return {b.input_work - a.input_work, b.energy() - a.energy(), b.dissipated - a.dissipated,
          b.exchanged - a.exchanged};
}

}  // namespace sandfish::run
