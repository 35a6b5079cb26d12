#pragma once
// The body-grain contact layer: grain-segment contacts with the same
// contact law as grain-grain contacts (contact/laws.hpp), mu = mu_bp; the
// segment counts as immovable in the law (reduced mass and radius the grain's).
// Exact sphere-against-prism geometry (contact/prism.hpp), broad phase
// through the DEM grid (Engine::grains_in_box). Forces are equal and
// opposite on grain and segment; each contact is tagged by segment and face.
// The layer adds the grains' forces into the engine's wrenches and returns
// each segment's force and torque (world frame, about the segment's COM).
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "sandfish/body/segments.hpp"
#include "sandfish/contact/laws.hpp"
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
  // material: the law and its parameters with mu = mu_bp and the engine's dt.
  BodyContactLayer(const body::SegmentedBody& body, const Material& material);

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

  // The contact history (laws with memory) for checkpoints: the last
  // apply()'s step and its contacts' history, by segment and grain id.
  void save_state(StateMap& s, const std::string& prefix) const;
  void restore_state(const StateMap& s, const std::string& prefix);

 private:
  template <typename Law>
  BodyContactStats apply_with(const Law& law, dem::Engine& engine,
                              const std::vector<SegmentPose>& poses,
                              std::vector<SegmentLoad>& loads);
  // One grain-segment contact of a force pass: what apply() adds to the
  // grain and to the sums once all segments are done.
  struct Hit {
    History nu;  // the contact's new history (laws with memory)
    std::uint64_t key = 0;
    std::uint32_t i = 0;  // the grain
    double f[3], t[3];    // force and torque on the grain
    double power_in, couple_power, dissipation, elastic;
  };
  std::vector<Prism> prisms_;
  Material material_;
  std::vector<std::uint32_t> candidates_;
  // Per segment, its contacts in candidate order; per thread, a broad-phase
  // list. The segments run in parallel, each into its own list; the lists
  // are then applied in segment order, so the sums are the same for any
  // thread count.
  std::vector<std::vector<Hit>> hits_;
  std::vector<double> seg_overlap_;
  std::vector<std::vector<std::uint32_t>> thread_candidates_;
  // History by (segment << 32 | grain id): committed at the start of the
  // first apply() of a new engine step (so apply() may be repeated within a
  // step), and as the last apply() left it.
  std::map<std::uint64_t, History> committed_, next_;
  double next_step_ = -1;  // the engine step next_ belongs to
};

}  // namespace sandfish::contact
