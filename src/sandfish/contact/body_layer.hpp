#pragma once
// The body-grain contact layer: grain-segment contacts with the same
// contact law as grain-grain contacts (contact/hertz.hpp), mu = mu_bp.
// Exact sphere-against-prism geometry (contact/prism.hpp), broad phase
// through the DEM grid (Engine::grains_in_box). Forces are equal and
// opposite on grain and segment; each contact is tagged by segment and face.
// The layer adds the grains' forces into the engine's wrenches and returns
// each segment's force and torque (world frame, about the segment's COM).
#include <array>
#include <vector>

#include "sandfish/body/segments.hpp"
#include "sandfish/contact/prism.hpp"
#include "sandfish/dem/engine.hpp"

namespace sandfish::contact {

// World pose and velocity of one segment: R's columns are the segment's body
// axes (x tail-to-snout, y lateral, z up) in world coordinates.
struct SegmentPose {
  V3 pos{0, 0, 0};  // centre of mass, m
  std::array<V3, 3> R{V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 1}};
  V3 vel{0, 0, 0};    // m/s
  V3 omega{0, 0, 0};  // rad/s
};

struct SegmentLoad {
  V3 force{0, 0, 0};   // N, on the segment from the grains
  V3 torque{0, 0, 0};  // N m about the segment's COM
  // Force by face kind (Side, TopBottom, TailCap, SnoutCap, Joint).
  std::array<V3, 5> by_face{};
  int contacts = 0;
};

struct BodyContactStats {
  int contacts = 0;
  double max_overlap = 0;  // overlap over grain diameter
  double power_in = 0;     // W, power the body delivers at its contacts, F . v_body
  double dissipation = 0;  // W, damping and friction in the body-grain contacts
  double elastic = 0;      // J, (2/5) k d^{5/2} summed over them
};

class BodyContactLayer {
 public:
  BodyContactLayer(const body::SegmentedBody& body, double k, double G_n, double mu, double kappa);

  // Add the grain-segment forces to the engine's wrenches (call between
  // Engine::compute_forces() and Engine::finish_step()), report the contacts'
  // power and energy to the engine's energy account, and return each
  // segment's load.
  BodyContactStats apply(dem::Engine& engine, const std::vector<SegmentPose>& poses,
                         std::vector<SegmentLoad>& loads);

  const std::vector<Prism>& prisms() const { return prisms_; }

  // Indices of grains that overlap any segment (to remove them before a run).
  std::vector<std::uint32_t> overlapping(dem::Engine& engine,
                                         const std::vector<SegmentPose>& poses);

 private:
  std::vector<Prism> prisms_;
  double k_, G_n_, mu_, kappa_;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace sandfish::contact
