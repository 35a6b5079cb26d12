#pragma once
// Structure-of-arrays grain state: everything about the grains that changes
// during a run, and so everything a checkpoint must hold. Arrays are permuted
// together when the engine re-sorts grains in space; `id` keeps each grain's
// identity across sorts.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sandfish::dem {

struct Grains {
  std::vector<double> x, y, z;     // position of the centre, m
  std::vector<double> vx, vy, vz;  // velocity, m/s
  std::vector<double> wx, wy, wz;  // angular velocity, rad/s
  std::vector<double> r;           // radius, m
  std::vector<std::uint32_t> id;   // stable identity, 0..N-1 at creation

  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
  void resize(std::size_t n);
  // Append a grain at rest.
  void add(double px, double py, double pz, double radius);
  // Keep only grains for which keep[i] is true; ids are kept (not renumbered).
  void filter(const std::vector<char>& keep);
  // Ids 0..N-1 in the current order (after removing grains).
  void renumber();
  // Reorder by `perm`: new grain i is old grain perm[i].
  void permute(const std::vector<std::uint32_t>& perm);
};

// The most overlapping pair of grains: overlap over their summed radii (0
// when none touch) and their indices; O(N) through a cell grid.
struct WorstPair {
  double overlap = 0;
  std::size_t a = 0, b = 0;
};
WorstPair worst_overlap(const Grains& g);

}  // namespace sandfish::dem
