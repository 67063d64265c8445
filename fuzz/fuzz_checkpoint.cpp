// libFuzzer harness: the DEM checkpoint reader, Simulation<D>::load_state
// (dem/src/checkpoint.cpp), which compress-demo --resume feeds from a file on
// disk. The input is a whole checkpoint; it is loaded into a copy of a small
// 2D and a small 3D scene (the one of the other dimension must refuse it).
//
// What must hold: a checkpoint is loaded or refused with forcenet::Error; a
// refused one leaves the simulation as it was; a loaded one steps on (or stops
// with Error, never a crash or a hang), and saving it, loading that and saving
// again gives the same bytes.
//
// Seeds: with FORCENET_FUZZ_WRITE_SEEDS=DIR set, start-up writes checkpoints
// of the scenes (fresh, after some steps, with springs) into DIR;
// scripts/fuzz.sh does that for every run, so the seeds follow the format.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fd = forcenet::dem;
using forcenet::fuzz::check;

fd::SimulationOptions scene_options() {
  fd::SimulationOptions o;
  o.model.law = fd::NormalLaw::Hertz;
  o.model.k_n = 1.0;
  o.model.gamma_n = 0.1;
  o.model.k_t = 6.0 / 7.0;
  o.model.gamma_t = 0.05;
  o.model.mu = 0.5;  // friction: the checkpoint carries springs and spins
  o.integrator = fd::IntegratorKind::Gear;
  o.dt = 0.02;
  o.skin = 0.2;
  return o;
}

// A few disks (spheres) in a box, close enough to touch once the walls move in.
template <int D>
fd::Simulation<D> scene() {
  fd::Simulation<D> sim(scene_options(), {0, 0, 0}, {3.2, 3.2, D == 3 ? 3.2 : 0.0});
  int k = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < (D == 3 ? 2 : 1); ++c, ++k) {
        typename fd::Simulation<D>::V x;
        x[0] = 1.0 + 1.0 * a;
        x[1] = 1.0 + 1.0 * b;
        if constexpr (D == 3) x[2] = 1.0 + 1.0 * c;
        typename fd::Simulation<D>::V v = fd::Simulation<D>::V::Zero();
        v[0] = 0.01 * (k % 3 - 1);
        const double r = k % 2 ? 0.5 : 0.49;
        sim.add_particle(x, v, r, 1.0, 0.4 * r * r);
      }
  return sim;
}

template <int D>
std::string bytes_of(const fd::Simulation<D>& sim) {
  std::ostringstream out;
  sim.save_state(out);
  return out.str();
}

template <int D>
const fd::Simulation<D>& pristine() {
  static const fd::Simulation<D> sim = scene<D>();
  return sim;
}

template <int D>
void seeds(const std::filesystem::path& dir) {
  auto sim = scene<D>();
  auto put = [&](const char* what) {
    std::ofstream(dir / ("checkpoint-" + std::to_string(D) + "d-" + what), std::ios::binary) << bytes_of(sim);
  };
  put("fresh");
  sim.run(10);
  put("stepped");
  sim.set_wall_speed(0.05);
  sim.run(400);  // walls in: the disks touch and carry springs
  put("squeezed");
}

// One dimension's turn: refuse cleanly, or load, step, and round-trip.
template <int D>
bool try_load(const std::string& input) {
  auto sim = pristine<D>();
  const std::string before = bytes_of(sim);
  try {
    std::istringstream in(input);
    sim.load_state(in);
  } catch (const forcenet::Error&) {
    check(bytes_of(sim) == before, "checkpoint: a refused checkpoint changed the simulation");
    return false;
  }
  const std::string saved = bytes_of(sim);
  auto again = pristine<D>();
  try {
    std::istringstream in(saved);
    again.load_state(in);
  } catch (const forcenet::Error&) {
    forcenet::fuzz::finding("checkpoint: what load_state accepted and save_state wrote is refused");
  }
  check(bytes_of(again) == saved, "checkpoint: save, load, save does not give the same bytes");
  try {
    (void)sim.snapshot();
    sim.run(4);
    (void)sim.kinetic_energy();
  } catch (const forcenet::Error&) {
    // A state that blows up says so; that is an answer.
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("FORCENET_FUZZ_WRITE_SEEDS")) {
    std::filesystem::create_directories(dir);
    seeds<2>(dir);
    seeds<3>(dir);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(forcenet::fuzz::as_text(data, size));
  const bool two = try_load<2>(input);
  const bool three = try_load<3>(input);
  check(!(two && three), "checkpoint: one checkpoint loaded into both a 2D and a 3D simulation");
  return 0;
}
