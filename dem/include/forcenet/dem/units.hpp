// The paper's material parameters (SI) and the unit system the DEM works in:
// length d_ave, mass m_bar, time tau_c from the paper's zeta(beta) formula
// (Kovalcinova, Taranto, Kondic, Sec. II). Everything inside the simulation is
// dimensionless in these units; this file converts once, at set-up.
#pragma once

#include <string>

#include "forcenet/dem/types.hpp"

namespace forcenet::dem {

enum class NormalLaw { Linear, Hertz };  // delta = 1, nu = 0  /  delta = 1.5, nu = 0.5

// Parameters in SI units, defaults as in the paper.
struct MaterialParameters {
  Real young_modulus = 23.45e3;     // Y [Pa], hydrogel (paper, Sec. II)
  Real poisson_ratio = 0.5;         // sigma
  Real mean_diameter = 1.735e-2;    // d_ave [m]
  Real mean_mass = 3.0e-3;          // m_bar [kg]
  Real compression_speed = 1.0e-4;  // v0 [m/s] (1e-2 cm/s)
};

// beta = delta - 1: 0 for the linear law, 0.5 for Hertz.
Real law_beta(NormalLaw law) noexcept;

// zeta(beta) = sqrt(pi) Gamma(1/(2+beta)) / ((1 + beta/2) Gamma((4+beta)/(4+2 beta)));
// zeta(0) = pi, zeta(0.5) = 2.9432.
Real zeta(Real beta);

// The scales of one parameter set and law, and the dimensionless constants
// the simulation needs.
struct Units {
  NormalLaw law = NormalLaw::Hertz;
  Real length = 0;      // d_ave [m]
  Real mass = 0;        // m_bar [kg]
  Real time = 0;        // tau_c [s]
  Real force = 0;       // m_bar d_ave / tau_c^2 [N]
  Real k_n_si = 0;      // 2Y / (3(1 - sigma^2)) d_ave^(1 - beta) [N / m^delta]
  Real k_n = 0;         // k_n in simulation units: k_n_si d_ave^(delta-1) tau_c^2 / m_bar
  Real v0 = 0;          // compression speed in simulation units (d_ave / tau_c)

  // Several lines, "name = value unit", for printing at start.
  std::string describe() const;
};

// Throws InputError for non-physical parameters (non-positive or non-finite
// values, Poisson ratio outside (-1, 0.5]).
Units make_units(const MaterialParameters& material, NormalLaw law);

std::string law_name(NormalLaw law);
NormalLaw parse_law(const std::string& name);  // "linear" or "hertz"; InputError otherwise

}  // namespace forcenet::dem
