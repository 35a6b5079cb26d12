#pragma once
// Default values shared by the scene schema (scene/schema.cpp, which writes
// them into docs/scene-reference.md) and the library's parameter structs
// (dem::EngineParams, swimmer::SwimmerConfig): each default number is written
// here once. The material is the paper's (Table 1, "Simulation").
#include <array>

namespace sandfish::defaults {

inline constexpr double density = 2470;    // kg/m^3, glass
inline constexpr double k = 2e6;           // kg s^-2 m^-1/2, Hertz stiffness
inline constexpr double G_n = 15;          // kg m^-1/2 s^-1, normal damping
inline constexpr double mu_pp = 0.10;      // grain-grain friction
inline constexpr double mu_pw = 0.10;      // grain-wall friction (the paper gives none: mu_pp)
inline constexpr double mu_bp = 0.27;      // grain-body friction
inline constexpr double slip_kappa = 0.1;  // friction regularisation (contact/hertz.hpp)
inline constexpr const char* contact_law = "paper";  // or hertz_mindlin (contact/laws.hpp)
inline constexpr double poisson_ratio = 0.22;        // glass; hertz_mindlin's tangential stiffness
inline constexpr double rolling_friction = 0.0;      // hertz_mindlin's mu_r (0: none)
inline constexpr double neighbour_skin = 3e-4;       // m, Verlet skin of the grain neighbour list
inline constexpr std::array<double, 3> gravity{0, 0, -9.81};         // m/s^2
inline constexpr std::array<double, 3> container{0.35, 0.15, 0.10};  // m, the paper's box
inline constexpr const char* solver = "mlcp";                        // multibody motor solver
inline constexpr int solver_iterations = 100;                        // sequential impulse only

// The pour: the paper's 50:50 mix of 3.0 and 3.4 mm spheres on a lattice.
inline constexpr std::array<double, 2> pour_diameters{3.0e-3, 3.4e-3};  // m
inline constexpr std::array<double, 2> pour_fractions{0.5, 0.5};
inline constexpr double pour_spacing = 1.15;  // lattice spacing, largest diameters
inline constexpr double pour_jitter = 0.05;   // lattice offsets, largest diameters
// The loosest interior volume fraction a bed of the paper's mix holds with
// friction up to loose_limit_friction and no rolling resistance: deposited at
// 0.60 (friction 0.5), hertz_mindlin at mu = 0.1 collapses to 0.620 and holds
// it; the paper law creeps past it (docs/physics.md, measured).
inline constexpr double loose_limit_friction = 0.1;
inline constexpr double loose_limit_phi = 0.620;

// The gait (paper eq. 1) at the paper's optimum.
inline constexpr double a_over_lambda = 0.22;
inline constexpr double frequency = 4.0;  // Hz
inline constexpr double periods = 1.0;    // wavelengths along the body

// Resistive force theory.
inline constexpr const char* rft_model = "3dof";
inline constexpr double rft_depth = 0.047;  // m, the body axis
inline constexpr int rft_cycles = 3;
inline constexpr int rft_steps_per_cycle = 200;

}  // namespace sandfish::defaults
