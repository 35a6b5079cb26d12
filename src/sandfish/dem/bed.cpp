#include "sandfish/dem/bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace sandfish::dem {

namespace {
double uniform(std::mt19937_64& rng) { return (rng() >> 11) * 0x1.0p-53; }
double sphere_volume(double d) { return std::numbers::pi / 6 * d * d * d; }
}  // namespace

double grains_to_fill(const PourSpec& spec, double floor_area, double height, double phi) {
  double mean_v = 0;
  for (size_t i = 0; i < spec.diameters.size(); ++i)
    mean_v += spec.fractions[i] * sphere_volume(spec.diameters[i]);
  return phi * floor_area * height / mean_v;
}

std::int64_t grains_for(const PourSpec& spec, double floor_area, double height, double phi) {
  return static_cast<std::int64_t>(std::llround(grains_to_fill(spec, floor_area, height, phi)));
}

Grains pour_lattice(const PourSpec& spec, const std::array<double, 3>& box) {
  std::mt19937_64 rng(spec.seed);
  const double dmax = *std::max_element(spec.diameters.begin(), spec.diameters.end());
  const double a = spec.spacing * dmax;
  const int nx = std::max(1, static_cast<int>(std::floor(box[0] / a)));
  const int ny = std::max(1, static_cast<int>(std::floor(box[1] / a)));
  // Margins so that jittered grains start clear of the walls and of each other.
  const double ox = 0.5 * (box[0] - (nx - 1) * a), oy = 0.5 * (box[1] - (ny - 1) * a);
  const double amp = std::min(spec.jitter * dmax, 0.5 * (a - dmax));
  // Exact size counts, shuffled.
  std::vector<double> sizes;
  const auto n = static_cast<size_t>(spec.count);
  for (size_t k = 0; k < spec.diameters.size(); ++k) {
    size_t want = (k + 1 == spec.diameters.size())
                      ? n - sizes.size()
                      : static_cast<size_t>(std::llround(spec.fractions[k] * n));
    for (size_t i = 0; i < want && sizes.size() < n; ++i) sizes.push_back(spec.diameters[k]);
  }
  for (size_t i = sizes.size(); i > 1; --i) std::swap(sizes[i - 1], sizes[rng() % i]);
  Grains g;
  g.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t layer = i / (nx * ny), in = i % (nx * ny);
    const double x = ox + (in % nx) * a + amp * (2 * uniform(rng) - 1);
    const double y = oy + (in / nx) * a + amp * (2 * uniform(rng) - 1);
    const double z = 0.5 * a + layer * a + amp * (2 * uniform(rng) - 1);
    g.add(x, y, z, 0.5 * sizes[i]);
    g.vz.back() = -spec.drop_speed;
  }
  return g;
}

double sphere_slab_volume(double z0, double r, double a, double b) {
  // Volume of the part of the sphere below height h: cap formula.
  auto below = [&](double h) {
    const double t = std::clamp(h - (z0 - r), 0.0, 2 * r);  // cap height from the bottom
    return std::numbers::pi * t * t * (3 * r - t) / 3;
  };
  return std::max(0.0, below(b) - below(a));
}

FillFractions fill_fractions(const Grains& g, const std::array<double, 3>& box) {
  FillFractions f;
  const size_t n = g.size();
  if (n == 0) return f;
  double vol = 0, rmean = 0;
  std::vector<double> z(n);
  for (size_t i = 0; i < n; ++i) {
    vol += 4.0 / 3.0 * std::numbers::pi * g.r[i] * g.r[i] * g.r[i];
    rmean += g.r[i];
    z[i] = g.z[i];
  }
  rmean /= static_cast<double>(n);
  const size_t k = static_cast<size_t>(std::floor(0.99 * static_cast<double>(n - 1)));
  std::nth_element(z.begin(), z.begin() + k, z.end());
  f.surface99 = z[k] + rmean;
  const double foot = box[0] * box[1];
  f.global = foot > 0 && f.surface99 > 0 ? vol / (foot * f.surface99) : 0;
  f.container = foot * box[2] > 0 ? vol / (foot * box[2]) : 0;
  return f;
}

InteriorFill interior_fill(const Grains& g, const std::array<double, 3>& box, double bin) {
  InteriorFill st;
  const size_t n = g.size();
  if (n == 0) return st;
  double dmean = 0, ztop = 0;
  for (size_t i = 0; i < n; ++i) {
    dmean += 2 * g.r[i];
    ztop = std::max(ztop, g.z[i] + g.r[i]);
  }
  dmean /= n;
  const double m = 2 * dmean;
  const double area = (box[0] - 2 * m) * (box[1] - 2 * m);
  st.margin = m;
  st.area = area;
  const int nb = std::max(1, static_cast<int>(std::ceil(ztop / bin)));
  std::vector<double> vol(nb, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (g.x[i] < m || g.x[i] > box[0] - m || g.y[i] < m || g.y[i] > box[1] - m) continue;
    const int b0 = std::max(0, static_cast<int>((g.z[i] - g.r[i]) / bin));
    const int b1 = std::min(nb - 1, static_cast<int>((g.z[i] + g.r[i]) / bin));
    for (int b = b0; b <= b1; ++b)
      vol[b] += sphere_slab_volume(g.z[i], g.r[i], b * bin, (b + 1) * bin);
  }
  std::vector<double>& phi = st.profile;
  phi.resize(nb);
  for (int b = 0; b < nb; ++b) phi[b] = vol[b] / (area * bin);
  // Bulk value: median of the profile's lower half; surface where phi < bulk / 2.
  std::vector<double> lower(phi.begin(), phi.begin() + std::max(1, nb / 2));
  std::nth_element(lower.begin(), lower.begin() + lower.size() / 2, lower.end());
  const double bulk = lower[lower.size() / 2];
  int top = nb;
  for (int b = nb - 1; b >= 0; --b)
    if (phi[b] >= 0.5 * bulk) {
      top = b + 1;
      break;
    }
  // Interpolate the crossing inside the top bin.
  st.surface_height = top * bin;
  if (top < nb && top > 0) {
    const double p0 = phi[top - 1], p1 = phi[top];
    st.surface_height = (top - 1 + 0.5 + (p0 - 0.5 * bulk) / std::max(1e-12, p0 - p1)) * bin;
  }
  // Interior volume fraction: exact sphere volume between 2 d above the floor and 2 d below the
  // surface.
  const double z0 = m, z1 = st.surface_height - m;
  double v = 0;
  for (size_t i = 0; i < n; ++i) {
    if (g.x[i] < m || g.x[i] > box[0] - m || g.y[i] < m || g.y[i] > box[1] - m) continue;
    v += sphere_slab_volume(g.z[i], g.r[i], z0, z1);
  }
  st.volume_fraction = z1 > z0 ? v / (area * (z1 - z0)) : 0;
  return st;
}

BedStats measure_bed(Engine& engine, double bin) {
  BedStats st;
  engine.compute_forces();
  const Grains& g = engine.grains();
  const auto& P = engine.params();
  const size_t n = g.size();
  if (n == 0) return st;
  const InteriorFill in = interior_fill(g, P.box, bin);
  const double m = in.margin, area = in.area;
  st.surface_height = in.surface_height;
  st.volume_fraction = in.volume_fraction;
  const std::vector<double>& phi = in.profile;
  const int nb = static_cast<int>(phi.size());
  st.fill = fill_fractions(g, P.box);
  // Coordination: grain-grain contacts per grain (walls not counted).
  {
    std::vector<std::uint32_t> count(n, 0);
    engine.for_each_contact([&](std::uint32_t i, std::uint32_t j, const double*, const double*) {
      ++count[i];
      ++count[j];
    });
    double sum = 0, sum_nr = 0;
    size_t nr = 0;
    for (size_t i = 0; i < n; ++i) {
      const double c = count[i];
      sum += c;
      if (c >= 2) {
        sum_nr += c;
        ++nr;
      }
    }
    st.coordination = sum / n;
    st.coordination_nonrattler = nr ? sum_nr / nr : 0;
  }
  // Stress profile from the contact virial: sigma = -(1/V) sum_c f_c (x) l_c, each
  // contact assigned to the depth bin of its midpoint, over interior columns.
  const int nd = std::max(1, static_cast<int>(std::floor(st.surface_height / bin)));
  std::vector<double> szz(nd, 0.0), str(nd, 0.0);
  engine.for_each_contact(
      [&](std::uint32_t i, std::uint32_t j, const double f[3], const double l[3]) {
        const double mx = 0.5 * (g.x[i] + g.x[j]), my = 0.5 * (g.y[i] + g.y[j]),
                     mz = 0.5 * (g.z[i] + g.z[j]);
        if (mx < m || mx > P.box[0] - m || my < m || my > P.box[1] - m) return;
        const int b = static_cast<int>((st.surface_height - mz) / bin);
        if (b < 0 || b >= nd) return;
        // f is the force on i, l = x_i - x_j: compressive contacts give f.l > 0.
        szz[b] += f[2] * l[2];
        str[b] += f[0] * l[0] + f[1] * l[1] + f[2] * l[2];
      });
  // Normal force distribution of the interior contacts (midpoint > 2 d from the side walls
  // and the floor, above 2 d below the surface).
  {
    std::vector<double> fn;
    engine.for_each_contact(
        [&](std::uint32_t i, std::uint32_t j, const double f[3], const double l[3]) {
          const double mx = 0.5 * (g.x[i] + g.x[j]), my = 0.5 * (g.y[i] + g.y[j]),
                       mz = 0.5 * (g.z[i] + g.z[j]);
          if (mx < m || mx > P.box[0] - m || my < m || my > P.box[1] - m) return;
          if (mz < m || mz > st.surface_height - m) return;
          const double ll = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
          if (ll > 0) fn.push_back(std::max(0.0, (f[0] * l[0] + f[1] * l[1] + f[2] * l[2]) / ll));
        });
    double mean = 0;
    for (const double x : fn) mean += x;
    if (!fn.empty() && mean > 0) {
      mean /= static_cast<double>(fn.size());
      st.mean_normal_force = mean;
      const int nf = 60;  // f / <f> from 0 to 6
      st.force_pdf.assign(nf, 0.0);
      for (const double x : fn) {
        const int b = static_cast<int>(x / mean / st.force_bin);
        if (b < nf) st.force_pdf[b] += 1;
      }
      for (double& p : st.force_pdf) p /= static_cast<double>(fn.size()) * st.force_bin;
    }
  }
  for (int b = 0; b < nd; ++b) {
    const double v = area * bin;
    st.depth.push_back((b + 0.5) * bin);
    st.sigma_zz.push_back(szz[b] / v);
    st.pressure.push_back(str[b] / (3 * v));
    const int pb = static_cast<int>((st.surface_height - (b + 0.5) * bin) / bin);
    st.phi_profile.push_back(pb >= 0 && pb < nb ? phi[pb] : 0);
  }
  return st;
}

}  // namespace sandfish::dem
