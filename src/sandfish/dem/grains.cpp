#include "sandfish/dem/grains.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <unordered_map>

namespace sandfish::dem {

namespace {
template <typename F>
void each_array(Grains& g, F&& f) {
  for (auto* a : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.r}) f(*a);
  f(g.id);
}
}  // namespace

void Grains::reserve(std::size_t n) {
  each_array(*this, [n](auto& a) { a.reserve(n); });
}
void Grains::resize(std::size_t n) {
  each_array(*this, [n](auto& a) { a.resize(n); });
}
void Grains::add(double px, double py, double pz, double radius) {
  const auto n = static_cast<std::uint32_t>(size());
  resize(n + 1);
  x[n] = px;
  y[n] = py;
  z[n] = pz;
  r[n] = radius;
  id[n] = n;
}
void Grains::filter(const std::vector<char>& keep) {
  each_array(*this, [&keep](auto& a) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (keep[i]) a[k++] = a[i];
    a.resize(k);
  });
}
void Grains::renumber() {
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::uint32_t>(i);
}

void Grains::permute(const std::vector<std::uint32_t>& perm) {
  const std::int64_t n = static_cast<std::int64_t>(perm.size());
  // One scratch array per element type: after the swap it holds the field
  // just permuted, whose storage the next field is gathered into.
  std::vector<double> real;
  std::vector<std::uint32_t> index;
  auto scratch = [&](auto& a) -> auto& {
    if constexpr (std::is_same_v<std::decay_t<decltype(a)>, std::vector<double>>)
      return real;
    else
      return index;
  };
  each_array(*this, [&](auto& a) {
    auto& out = scratch(a);
    out.resize(a.size());
#pragma omp parallel for schedule(static) if (n >= 2000)  // the engine's kParallelMin
    for (std::int64_t i = 0; i < n; ++i) out[i] = a[perm[i]];
    a.swap(out);
  });
}

// The largest overlap of any two grains over their summed radii, and the
// pair (a cell grid of the largest diameter: O(N)).
WorstPair worst_overlap(const dem::Grains& g) {
  WorstPair w;
  const std::size_t n = g.size();
  if (n < 2) return w;
  double rmax = 0;
  for (const double r : g.r) rmax = std::max(rmax, r);
  const double cell = 2 * rmax;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (static_cast<std::uint64_t>(i & 0x1fffff) << 42) |
           (static_cast<std::uint64_t>(j & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(k & 0x1fffff);
  };
  auto idx = [&](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  for (std::size_t i = 0; i < n; ++i)
    grid[key(idx(g.x[i]), idx(g.y[i]), idx(g.z[i]))].push_back(static_cast<std::uint32_t>(i));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t ci = idx(g.x[i]), cj = idx(g.y[i]), ck = idx(g.z[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(ci + dx, cj + dy, ck + dz));
          if (it == grid.end()) continue;
          for (const std::uint32_t j : it->second) {
            if (j <= i) continue;
            const double ddx = g.x[i] - g.x[j], ddy = g.y[i] - g.y[j], ddz = g.z[i] - g.z[j];
            const double rs = g.r[i] + g.r[j];
            const double o = (rs - std::sqrt(ddx * ddx + ddy * ddy + ddz * ddz)) / rs;
            if (o > w.overlap) w = {o, i, j};
          }
        }
  }
  return w;
}

}  // namespace sandfish::dem
