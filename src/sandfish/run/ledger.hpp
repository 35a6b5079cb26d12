#pragma once
// Energy balance of the medium between two states of the engine's energy
// account (dem::Ledger; docs/physics.md, "Energy balance").
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "sandfish/dem/engine.hpp"

namespace sandfish::run {

// input work = change of the medium's energy + dissipation - region exchange;
// the residual is the misfit over the largest of those terms.
inline nlohmann::json medium_balance(const dem::Ledger& a, const dem::Ledger& b) {
  const double W = b.input_work - a.input_work, dE = b.energy() - a.energy();
  const double D = b.dissipated - a.dissipated, X = b.exchanged - a.exchanged;
  const double scale = std::max({std::abs(W), std::abs(D), std::abs(dE), std::abs(X)});
  return {{"input_work_j", W},
          {"medium_energy_change_j", dE},
          {"dissipated_j", D},
          {"region_exchange_j", X},
          {"residual", scale > 0 ? (W - dE - D + X) / scale : 0.0}};
}

}  // namespace sandfish::run
