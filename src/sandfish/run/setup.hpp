#pragma once
// From a Scene to what the engine needs: the time step (with its refusal
// rule), engine parameters and the initial grains.
#include <string>

#include "sandfish/dem/engine.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/swimmer/multibody.hpp"

namespace sandfish::run {

struct TimeStep {
  double dt = 0;                 // s
  double contact_time = 0;       // s, shortest expected contact (two smallest grains)
  double steps_per_contact = 0;  // contact_time / dt
  bool automatic = true;
};

// dt: auto gives contact_time / steps_per_contact; an explicit dt with fewer
// than min_steps_per_contact steps is refused with a SceneError naming the
// safe value.
// The step is also refused (SceneError, naming the keys that set it) unless
// it is finite and positive and the run takes between 1 and 1e9 steps.
TimeStep choose_time_step(const scene::Scene& s, double smallest_radius);
// The same without those checks.
TimeStep choose_unchecked(const scene::Scene& s, double smallest_radius);

// The segmented body of a scene's `swimmer` section (mesh loaded and checked).
body::SegmentedBody swimmer_body(const scene::Scene& s);

// The swimmer of a scene's `swimmer` section, stepping with dt.
swimmer::SwimmerConfig swimmer_config(const scene::Scene& s, double dt);

// Radius of the smallest grain the scene will hold (reads a bed file's radii).
double smallest_radius(const scene::Scene& s);

dem::EngineParams engine_params(const scene::Scene& s, double dt);

// The grains of a scene's `bed` section, in whichever format it names
// (validated: io::validate).
io::GrainFile load_bed(const scene::Scene& s);

// The number of grains a scene will hold, before building them (a bed
// file's row count is read without its data), and the key that sets it.
struct GrainCount {
  double n = 0;
  std::string key;  // pour.count, container.size, bed.file or grains.positions
};
GrainCount expected_grains(const scene::Scene& s);
// Bytes a run of n grains takes at its peak (measured: docs/benchmark.md).
double memory_estimate(const scene::Scene& s, double n);
// Refuses (SceneError at the key that sets the count) a scene whose estimate
// exceeds max_bytes (0: three quarters of the machine's memory).
void check_memory(const scene::Scene& s, double max_bytes);

// Initial grains from the scene's grains, pour or bed section. For a bed
// file, `container` is set to the file's container.
dem::Grains initial_grains(const scene::Scene& s, std::array<double, 3>& container);

}  // namespace sandfish::run
