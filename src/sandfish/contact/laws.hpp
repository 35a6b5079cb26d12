#pragma once
// Contact laws as types (LAMMPS's granular sub-models are the pattern). A law
// is one definition of a contact's normal force, friction, elastic energy and
// dissipation; the grain-grain (dem/pair_kernel.cpp), grain-wall
// (dem/walls.cpp) and grain-body (contact/body_layer.cpp) kernels are
// templates over it, so there is no virtual call per contact.
//
//   PaperLaw      the paper's eq. 2: Hertz normal force with viscoelastic
//                 damping, Coulomb friction regularised at vanishing slip
//                 (contact/hertz.hpp). No memory. The default.
//   HertzMindlin  the same normal force; a tangential spring (Mindlin's
//                 stiffness k_t = r_t dF_n/dd, r_t = 2(1-nu)/(2-nu)) with a
//                 dashpot, capped by Coulomb, so a contact sticks exactly
//                 below mu F_n; optional rolling resistance as a second
//                 spring-dashpot-slider on the rolling displacement, capped
//                 at mu_r R* F_n (LAMMPS's `tangential mindlin`, `rolling
//                 sds`). Each contact carries its springs' displacements
//                 (History) from step to step.
//
// Every law's force() has the same arguments, scalars so that the pair kernel
// can call it inside a vectorised loop:
//   d        overlap (>= 0; 0: not touching, the result is zero)
//   n        unit normal from B to A (the direction A is pushed)
//   v        velocity of A's contact point minus B's
//   w        angular velocity of A minus B's (rolling; PaperLaw ignores it)
//   m_a, m_b the two masses (the paper law's friction cap; m_b = 0: B cannot
//            move, a wall or a body)
//   R_eff    reduced radius r_A r_B / (r_A + r_B) (r_A for a wall or body)
//   old, nu  the contact's history before and after this force pass
// and writes the force on A (f), the rolling couple on A (m; B gets -m), the
// contact's elastic energy (e, J) and the power it dissipates (p, W). The
// dissipation is what the energy account integrates (docs/physics.md): the
// elastic power less the power the force gives the pair, less the rate of
// change of the springs' stored energy.
#include <cmath>

#include "sandfish/contact/hertz.hpp"

namespace sandfish::contact {

enum class LawKind { Paper, HertzMindlin };

// One contact's memory (HertzMindlin): the tangential spring's displacement
// (m, A's contact point relative to B's, in the tangent plane), the rolling
// spring's (m), and the energy the two store (J). Zero when not touching.
struct alignas(64) History {
  double xi[3] = {0, 0, 0};
  double roll[3] = {0, 0, 0};
  double energy = 0;
  double pad_ = 0;
};

// What a kernel needs to build its law: the scene's material for one kind of
// contact (mu is mu_pp, mu_pw or mu_bp).
struct Material {
  LawKind kind = LawKind::Paper;
  double k = 0;                 // kg s^-2 m^-1/2
  double G_n = 0;               // kg m^-1/2 s^-1
  double mu = 0;                // sliding friction
  double kappa = 0;             // PaperLaw's friction regularisation (hertz.hpp)
  double dt = 0;                // s, the time step
  double poisson = 0;           // HertzMindlin: Poisson's ratio (tangential stiffness)
  double rolling_friction = 0;  // HertzMindlin: mu_r (0: no rolling resistance)
};

struct PaperLaw {
  static constexpr bool kHistory = false;
  double k, G_n, mu;
  double kc;  // friction cap per unit reduced mass: kappa/dt (2/7), hertz.hpp
  explicit PaperLaw(const Material& m)
      : k(m.k), G_n(m.G_n), mu(m.mu), kc(m.kappa / m.dt * (2.0 / 7.0)) {}
  // The cap on the stick-phase damping rate (kg/s) for masses m_a and m_b
  // (m_b = 0: B cannot move, the reduced mass is m_a).
  double c_max(double m_a, double m_b) const {
    return m_b > 0 ? kc * m_a * m_b / (m_a + m_b) : kc * m_a;
  }

  inline double force(double d, double nx, double ny, double nz, double vx, double vy, double vz,
                      double, double, double, double m_a, double m_b, double, const History*,
                      History*, double& fx, double& fy, double& fz, double& mx, double& my,
                      double& mz, double& e, double& p) const {
    const double fn =
        contact_force(k, G_n, mu, c_max(m_a, m_b), d, nx, ny, nz, vx, vy, vz, fx, fy, fz);
    mx = my = mz = 0;
    e = elastic_energy(k, d);
    p = dissipated_power(k, d, vx * nx + vy * ny + vz * nz, fx * vx + fy * vy + fz * vz);
    return fn;
  }
};

struct HertzMindlin {
  static constexpr bool kHistory = true;
  double k, G_n, mu, dt;
  double kt_ratio;  // k_t / (dF_n/dd) = 2(1-nu)/(2-nu)
  double gt_ratio;  // tangential damping over G_n: sqrt(kt_ratio)
  double mu_r;      // rolling friction
  explicit HertzMindlin(const Material& m)
      : k(m.k),
        G_n(m.G_n),
        mu(m.mu),
        dt(m.dt),
        kt_ratio(2 * (1 - m.poisson) / (2 - m.poisson)),
        gt_ratio(std::sqrt(2 * (1 - m.poisson) / (2 - m.poisson))),
        mu_r(m.rolling_friction) {}
  // Tangential stiffness (N/m) and damping (kg/s) at overlap d: Mindlin's
  // k_t = r_t (3/2) k d^{1/2}; the dashpot G_t d^{1/2}, G_t = sqrt(r_t) G_n (the
  // normal mode's damping ratio; LIGGGHTS's choice).
  double k_t(double d) const { return kt_ratio * 1.5 * k * std::sqrt(d); }
  double g_t(double d) const { return gt_ratio * G_n * std::sqrt(d); }

  // One spring-dashpot-slider in the tangent plane: the old displacement s
  // turned into the plane (length kept), advanced by u dt, the force
  // -kt s - gt u capped at cap (the displacement then shrunk to match).
  // Returns the stored energy.
  static inline double slider(const double so[3], double nx, double ny, double nz, double ux,
                              double uy, double uz, double kt, double gt, double cap, double dt,
                              double s[3], double F[3]) {
    const double sn = so[0] * nx + so[1] * ny + so[2] * nz;
    double s0 = so[0] - sn * nx, s1 = so[1] - sn * ny, s2 = so[2] - sn * nz;
    const double lo2 = so[0] * so[0] + so[1] * so[1] + so[2] * so[2];
    const double ln2 = s0 * s0 + s1 * s1 + s2 * s2;
    const double scale = ln2 > 0 ? std::sqrt(lo2 / ln2) : 0.0;
    s0 = s0 * scale + ux * dt;
    s1 = s1 * scale + uy * dt;
    s2 = s2 * scale + uz * dt;
    double F0 = -kt * s0 - gt * ux, F1 = -kt * s1 - gt * uy, F2 = -kt * s2 - gt * uz;
    const double Fm = std::sqrt(F0 * F0 + F1 * F1 + F2 * F2);
    if (Fm > cap) {
      const double c = Fm > 0 ? cap / Fm : 0.0;
      F0 *= c;
      F1 *= c;
      F2 *= c;
      // The spring alone carries the capped force less the dashpot's.
      const double ik = kt > 0 ? -1.0 / kt : 0.0;
      s0 = (F0 + gt * ux) * ik;
      s1 = (F1 + gt * uy) * ik;
      s2 = (F2 + gt * uz) * ik;
    }
    s[0] = s0, s[1] = s1, s[2] = s2;
    F[0] = F0, F[1] = F1, F[2] = F2;
    return 0.5 * kt * (s0 * s0 + s1 * s1 + s2 * s2);
  }

  inline double force(double d, double nx, double ny, double nz, double vx, double vy, double vz,
                      double wx, double wy, double wz, double, double, double R_eff,
                      const History* old, History* nu, double& fx, double& fy, double& fz,
                      double& mx, double& my, double& mz, double& e, double& p) const {
    if (!(d > 0)) {
      *nu = History{};
      fx = fy = fz = mx = my = mz = e = p = 0;
      // A contact that opened releases what its springs stored.
      p = old->energy / dt;
      return 0;
    }
    const double v_n = vx * nx + vy * ny + vz * nz;
    const double fn = normal_force(k, G_n, d, v_n);
    const double kt = k_t(d), gt = g_t(d);
    // Tangential slip velocity and the tangential spring.
    const double ux = vx - v_n * nx, uy = vy - v_n * ny, uz = vz - v_n * nz;
    double Ft[3];
    double E = slider(old->xi, nx, ny, nz, ux, uy, uz, kt, gt, mu * fn, dt, nu->xi, Ft);
    fx = fn * nx + Ft[0];
    fy = fn * ny + Ft[1];
    fz = fn * nz + Ft[2];
    mx = my = mz = 0;
    double roll_power = 0;
    if (mu_r > 0) {
      // Rolling velocity R* (w x n); the couple on A is R* n x F_r, whose
      // power on the pair is F_r . (rolling velocity).
      const double rx = R_eff * (wy * nz - wz * ny), ry = R_eff * (wz * nx - wx * nz),
                   rz = R_eff * (wx * ny - wy * nx);
      double Fr[3];
      E += slider(old->roll, nx, ny, nz, rx, ry, rz, kt, gt, mu_r * fn, dt, nu->roll, Fr);
      mx = R_eff * (ny * Fr[2] - nz * Fr[1]);
      my = R_eff * (nz * Fr[0] - nx * Fr[2]);
      mz = R_eff * (nx * Fr[1] - ny * Fr[0]);
      roll_power = Fr[0] * rx + Fr[1] * ry + Fr[2] * rz;
    } else {
      nu->roll[0] = nu->roll[1] = nu->roll[2] = 0;
    }
    nu->energy = E;
    e = elastic_energy(k, d) + E;
    p = dissipated_power(k, d, v_n, fx * vx + fy * vy + fz * vz) - roll_power -
        (E - old->energy) / dt;
    return fn;
  }
};

// Runs f(law) with the material's law as its concrete type.
template <typename F>
decltype(auto) with_law(const Material& m, F&& f) {
  if (m.kind == LawKind::HertzMindlin) return f(HertzMindlin(m));
  return f(PaperLaw(m));
}

}  // namespace sandfish::contact
