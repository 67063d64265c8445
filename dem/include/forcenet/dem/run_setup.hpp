// From a preset name and a handful of overrides to everything a compression
// run needs, and the fingerprint that names its trajectory. compress-demo and
// the Python package both start runs through this, so the same arguments give
// the same trajectory whichever front-end asked for it.
#pragma once

#include <cstdint>
#include <string>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/dem/units.hpp"

namespace forcenet::dem {

// Overrides of a preset; a zero (or, for damping_limit, a negative) value
// keeps the preset's or the library's own choice.
struct RunOptions {
  std::string preset = "2d-hertz";
  std::string size = "small";
  std::string integrator;  // empty: the preset's
  double dt = 0;           // 0: the preset's
  double restitution = 0.5;
  double mu = 0.5;
  std::uint64_t relax_window = 0;  // 0: the preset's
  double rho_max = 0;              // 0: the preset's
  double mean_force_cap = 0;       // 0: none
  double damping_limit = -1;       // < 0: the library default
  // The sensitivity knobs (docs/dem.md, "Sensitivity options"); their
  // defaults are the presets' own choices.
  std::string rule;                 // zero-force rule: empty (the preset's, attractive), "attractive", "literal"
  double tangential_damping = -1;   // gamma_t / gamma_n; < 0: the preset's (1)
  bool wall_friction = true;        // friction at the walls as between particles
  double wall_speed_factor = 1;     // v0 times this
  std::string start;                // empty (the preset's, grid), "grid", "random"
  // The readings of the contact law (docs/dem.md, "Readings of the contact
  // law"); empty: the default. Their lines appear in the fingerprint only
  // when they are not the default, so a default run's run.txt is unchanged.
  std::string spring_at_cap;  // "rescale" (default), "none", "lammps"
  std::string slip_velocity;  // "full" (default), "translational"
  std::string wall_material;  // "particle" (default: the particles' own law), "plexiglass"
  // Threads stepping the one simulation (SimulationOptions::threads); not
  // part of the fingerprint: every count gives the same trajectory.
  unsigned threads = 1;
};

// What the options resolve to for one seed.
struct RunSetup {
  Preset preset;
  Units units;
  SimulationOptions sim;
};

// Throws InputError for an unknown preset, size or integrator. Values the
// simulation cannot run with are refused later, when the protocol is built.
RunSetup make_run_setup(const RunOptions& options, std::uint64_t seed);

// Everything that determines the trajectory, one "key = value" per line
// (compress-demo's run.txt: a resumed run must match it exactly).
std::string run_fingerprint(const Preset& preset, const SimulationOptions& sim);

// Whether a run.txt read back names the same trajectory as these settings.
// Besides the exact text, run.txt files written before the sensitivity knobs
// existed (without their lines) match when every knob is at its default,
// since those runs followed the same trajectory.
bool fingerprint_matches(const std::string& recorded, const Preset& preset, const SimulationOptions& sim);
// The same for a text that ends with run_fingerprint (ensemble.txt).
bool fingerprint_matches(const std::string& recorded, const std::string& now, const Preset& preset,
                         const SimulationOptions& sim);

}  // namespace forcenet::dem
