#pragma once
// Bed preparation and measurement: pour a bidisperse mix from a loose
// lattice, and measure a settled bed (volume fraction, coordination number,
// pressure against depth).
#include <array>
#include <cstdint>
#include <vector>

#include "sandfish/defaults.hpp"
#include "sandfish/dem/engine.hpp"
#include "sandfish/dem/grains.hpp"

namespace sandfish::dem {

struct PourSpec {
  std::vector<double> diameters{defaults::pour_diameters.begin(), defaults::pour_diameters.end()};
  std::vector<double> fractions{defaults::pour_fractions.begin(), defaults::pour_fractions.end()};
  std::int64_t count = 0;
  double spacing = defaults::pour_spacing;  // lattice spacing in largest diameters
  double jitter = defaults::pour_jitter;    // in largest diameters
  double drop_speed = 0;                    // m/s, downward
  std::uint64_t seed = 1;
};

// Number of grains that fill a box of floor area A and height h at volume
// fraction phi (grains_to_fill: unrounded, for estimates of any size).
double grains_to_fill(const PourSpec& spec, double floor_area, double height, double phi);
std::int64_t grains_for(const PourSpec& spec, double floor_area, double height, double phi);
// Lattice of grains above the floor of the container, sizes shuffled by seed.
Grains pour_lattice(const PourSpec& spec, const std::array<double, 3>& box);

// Volume of a sphere (centre z0, radius r) between heights a < b (exact caps).
double sphere_slab_volume(double z0, double r, double a, double b);

// The bed's fill as a whole (docs/physics.md, "Which volume fraction"): all
// grain volume over the footprint times the surface height, the surface at
// the 99th percentile of grain centres plus the mean radius (`global`); and
// all grain volume over the container's volume (`container`: how the paper
// sets its 0.60, and how `pour.volume_fraction` picks the grain count).
struct FillFractions {
  double global = 0, container = 0;
  double surface99 = 0;  // m, the global measure's surface height
};
FillFractions fill_fractions(const Grains& g, const std::array<double, 3>& box);

// The interior's volume fraction without a force pass (cheap enough to watch
// during preparation): the profile over the interior columns (centres > 2
// mean diameters from the side walls) in bins of `bin`, the surface where it
// falls below half its bulk value, and the exact sphere volume between 2 mean
// diameters above the floor and 2 below the surface.
struct InteriorFill {
  double surface_height = 0;    // m
  double volume_fraction = 0;   // interior
  double margin = 0;            // m, 2 mean diameters: the interior's distance from the walls
  double area = 0;              // m^2, the interior columns' footprint
  std::vector<double> profile;  // per bin from the floor up
};
InteriorFill interior_fill(const Grains& g, const std::array<double, 3>& box, double bin);

struct BedStats {
  double surface_height = 0;   // m, where the volume fraction falls below half its bulk value
  double volume_fraction = 0;  // interior: > 2 mean diameters from walls, floor and surface
  FillFractions fill;          // the whole bed's (global, container)
  double coordination = 0;     // mean grain-grain contacts per grain (all grains)
  double coordination_nonrattler = 0;  // same, over grains with >= 2 contacts
  std::vector<double> depth;           // m, bin centres below the surface
  std::vector<double> pressure;        // Pa, mean normal stress -tr(sigma)/3 in each depth bin
  std::vector<double> sigma_zz;        // Pa, vertical normal stress in each depth bin
  std::vector<double> phi_profile;     // volume fraction in each bin
  // Normal force distribution of the interior grain-grain contacts: P(f/<f>)
  // as a probability density in bins of width force_bin from 0.
  double mean_normal_force = 0;  // N
  double force_bin = 0.1;
  std::vector<double> force_pdf;
};

// Measure a bed from the engine's current state (runs one force pass).
BedStats measure_bed(Engine& engine, double bin_height);

}  // namespace sandfish::dem
