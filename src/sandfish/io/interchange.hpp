#pragma once
// Beds in the formats other DEM tools use, both ways:
//   LAMMPS data files, atom_style sphere: "Atoms # sphere" rows (id type
//     diameter density x y z) and an optional "Velocities" section (id vx vy
//     vz wx wy wz); one atom type per distinct radius, in increasing order.
//     The box is the container's footprint (0..Lx, 0..Ly) and a z range that
//     holds every grain; the first line (a comment to LAMMPS) records the
//     container and density so that sandfish reads its own exports back
//     exactly (17 significant digits).
//   LAMMPS dump files (`dump ... custom`): the last snapshot; columns named
//     by "ITEM: ATOMS": id, x y z (or xu yu zu, or scaled xs ys zs), radius
//     or diameter, and optionally vx vy vz and omegax omegay omegaz; grains
//     in atom-id order. Reading only.
//   CSV: a header naming the columns x, y, z, radius and optionally vx, vy,
//     vz (any order), one grain per row.
// Lengths are multiplied by `length_unit` (metres per file unit) on reading
// and divided by it on writing; velocities likewise (per second).
#include <string>

#include "sandfish/io/grainfile.hpp"

namespace sandfish::io {

// `container`: the container to use where the file has none (CSV, or a data
// file sandfish did not write); `density` likewise.
GrainFile read_lammps_data(const std::string& path, double length_unit,
                           const std::array<double, 3>& container, double density);
GrainFile read_lammps_dump(const std::string& path, double length_unit,
                           const std::array<double, 3>& container, double density);
GrainFile read_csv_grains(const std::string& path, double length_unit,
                          const std::array<double, 3>& container, double density);
void write_lammps_data(const std::string& path, const GrainFile& f, double length_unit = 1);
void write_csv_grains(const std::string& path, const GrainFile& f, double length_unit = 1);

// The number of grains a file declares (LAMMPS: its "atoms" line, a dump's
// first snapshot; CSV: its rows), without reading them.
std::size_t count_grains(const std::string& path, const std::string& format);

}  // namespace sandfish::io
