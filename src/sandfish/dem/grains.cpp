#include "sandfish/dem/grains.hpp"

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
  each_array(*this, [&perm](auto& a) {
    auto old = a;
    for (std::size_t i = 0; i < perm.size(); ++i) a[i] = old[perm[i]];
  });
}

}  // namespace sandfish::dem
