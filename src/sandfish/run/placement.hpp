#pragma once
// Placing a body in a prepared bed, shared by the `swim` and `drag` kinds:
// removing the grains it overlaps, and the engine's active region around it.
#include <string>
#include <vector>

#include "sandfish/contact/body_layer.hpp"
#include "sandfish/dem/engine.hpp"
#include "sandfish/scene/scene.hpp"

namespace sandfish::run {

// The engine's active region around bodies: every segment's centre +- reach
// + margin, with the whole column above (docs/physics.md, "Active region").
dem::Region region_around(const std::vector<contact::SegmentPose>& poses, double reach,
                          double margin);

// The smallest grain diameter in the engine (the bin of the bed's surface
// measurement, as the bed kind uses it), m.
double smallest_diameter(const dem::Engine& e);

// Remove the grains that overlap the bodies at `poses`; returns how many.
std::size_t remove_overlapping(contact::BodyContactLayer& layer, dem::Engine& e,
                               const std::vector<contact::SegmentPose>& poses);

// Refuse an active margin (scene key `key`) that would freeze grains touching
// the body: less than a grain diameter plus the skin. 0 (every grain) is fine.
void check_active_margin(const scene::Scene& s, const std::string& key, double margin,
                         const dem::Engine& e);

}  // namespace sandfish::run
