#include "forcenet/dem/protocol.hpp"

#include "message_format.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <ostream>
#include <vector>

#include "forcenet/error.hpp"

namespace forcenet::dem {

namespace {
using detail::number;
}  // namespace

Preset make_preset(const std::string& name, const std::string& size, std::uint64_t seed) {
  Preset p;
  p.name = name;
  p.size = size;
  if (name == "2d-hertz") {
    p.dim = 2;
    p.law = NormalLaw::Hertz;
    p.protocol.rho_max = 0.906;
  } else if (name == "2d-linear") {
    p.dim = 2;
    p.law = NormalLaw::Linear;
    p.protocol.rho_max = 0.890;
  } else if (name == "3d-hertz") {
    p.dim = 3;
    p.law = NormalLaw::Hertz;
    p.protocol.rho_max = 0.710;
  } else {
    throw InputError("unknown preset '" + name + "' (expected 2d-hertz, 2d-linear or 3d-hertz)");
  }
  const bool paper = size == "paper";
  if (!paper && size != "small") throw InputError("unknown size '" + size + "' (expected small or paper)");
  // Paper: 50 x 50 d_ave with ~2000 disks, 20^3 with ~4000 spheres (Sec. II);
  // its smaller systems are 25 x 25 and 10^3, with a quarter / an eighth as many.
  p.packing.dim = p.dim;
  if (p.dim == 2) {
    p.packing.box_side = paper ? 50 : 25;
    p.packing.count = paper ? 2000 : 500;
    p.dt = 0.02;
  } else {
    p.packing.box_side = paper ? 20 : 10;
    p.packing.count = paper ? 4000 : 500;
    p.dt = 0.005;
  }
  p.packing.seed = seed;
  const Units units = make_units(MaterialParameters{}, p.law);
  p.packing.initial_speed = units.v0;
  p.model.law = p.law;
  p.protocol.wall_speed = units.v0;
  // The paper's window (1.5e5 steps) for paper size; small systems relax
  // faster (fewer particles, shorter sound crossing), a shorter window keeps
  // them at a few minutes.
  p.protocol.relax_window = paper ? 150000 : 20000;
  return p;
}

template <int D>
CompressionProtocol<D>::CompressionProtocol(const SimulationOptions& sim_options, const Packing& packing,
                                            const ProtocolOptions& options)
    : sim_(sim_options, packing.lo, packing.hi), options_(options) {
  if (packing.dim != D)
    throw InputError("packing: dimension " + std::to_string(packing.dim) + " does not match the simulation's " +
                     std::to_string(D));
  const std::size_t n = packing.size();
  if (n == 0) throw InputError("packing: no particles");
  if (packing.position.size() != n || packing.velocity.size() != n || packing.mass.size() != n ||
      packing.inertia.size() != n)
    throw InputError("packing: " + std::to_string(n) + " radii but " + std::to_string(packing.position.size()) +
                     " positions, " + std::to_string(packing.velocity.size()) + " velocities, " +
                     std::to_string(packing.mass.size()) + " masses and " + std::to_string(packing.inertia.size()) +
                     " moments of inertia; all must be equal");
  const auto& o = options_;
  if (!(o.delta_rho > 0) || !(o.delta_rho < 1))
    throw InputError("delta_rho = " + number(o.delta_rho) + " must lie in (0, 1)");
  if (!(o.rho_max > 0) || !(o.rho_max < 1)) throw InputError("rho_max = " + number(o.rho_max) + " must lie in (0, 1)");
  if (!(o.wall_speed > 0) || !std::isfinite(o.wall_speed))
    throw InputError("wall speed = " + number(o.wall_speed) + " d_ave/tau_c must be finite and > 0");
  if (o.relax_window == 0) throw InputError("relax_window = 0 steps; must be >= 1");
  if (o.ke_sample_interval == 0 || o.ke_sample_interval > o.relax_window)
    throw InputError("ke_sample_interval = " + std::to_string(o.ke_sample_interval) +
                     " steps must lie in [1, relax_window = " + std::to_string(o.relax_window) + "]");
  if (!(o.ke_fluctuation > 0) || !std::isfinite(o.ke_fluctuation))
    throw InputError("ke_fluctuation = " + number(o.ke_fluctuation) + " must be finite and > 0");
  if (!(o.ke_floor >= 0) || !std::isfinite(o.ke_floor))
    throw InputError("ke_floor = " + number(o.ke_floor) + " must be finite and >= 0");
  if (o.max_relax_windows == 0) throw InputError("max_relax_windows = 0; must be >= 1");
  if (!(o.mean_force_cap > 0)) throw InputError("mean_force_cap = " + number(o.mean_force_cap) + " must be > 0");
  for (std::size_t i = 0; i < packing.size(); ++i) {
    Vec<D> x, v;
    for (int a = 0; a < D; ++a) {
      x[a] = packing.position[i][a];
      v[a] = packing.velocity[i][a];
    }
    sim_.add_particle(x, v, packing.radius[i], packing.mass[i], packing.inertia[i]);
  }
  const Real rho0 = sim_.packing_fraction();
  if (rho0 >= o.rho_max)
    throw InputError("rho_max = " + number(o.rho_max) + " is not above the initial packing fraction " + number(rho0) +
                     " (the targets must increase)");
  // Every check a run makes before its first step, now, before the caller
  // writes anything (dt bound, overlaps, particles inside the walls).
  sim_.validate_initial_state();
  first_index_ = static_cast<std::int64_t>(std::floor(rho0 / o.delta_rho + 1e-9)) + 1;
}

template <int D>
Real CompressionProtocol<D>::next_target() const {
  const Real t = static_cast<Real>(first_index_ + static_cast<std::int64_t>(stage_)) * options_.delta_rho;
  return std::min(t, options_.rho_max);
}

template <int D>
StageResult CompressionProtocol<D>::run_stage() {
  if (done_) throw Error("the protocol has finished");
  const auto start = std::chrono::steady_clock::now();
  StageResult r;
  r.stage = stage_;
  r.target_rho = next_target();
  const std::uint64_t step0 = sim_.step_count();
  try {
    // Compression: the box shrinks by 2 v dt per axis and step; estimate the
    // steps to the target, then finish one step at a time (round-off).
    const Real v = options_.wall_speed, dt = sim_.options().dt;
    const Real target_volume = sim_.particle_volume() / r.target_rho;
    std::uint64_t lo = 0, hi = 1;
    auto volume_after = [&](std::uint64_t k) {
      Real vol = 1;
      for (int a = 0; a < D; ++a) vol *= std::max<Real>(0, sim_.box_hi()[a] - sim_.box_lo()[a] - 2 * v * dt * static_cast<Real>(k));
      return vol;
    };
    while (volume_after(hi) > target_volume) {
      // Only a wall speed times dt below ~1e-18 of the box gets here; without
      // the check hi would wrap to 0 and the loop never end.
      if (hi > (std::uint64_t{1} << 62))
        throw InputError("wall speed " + number(v) + " x dt " + number(dt) +
                         " is too small to reach the target packing fraction in 2^62 steps");
      hi *= 2;
    }
    while (hi - lo > 1) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      (volume_after(mid) > target_volume ? lo : hi) = mid;
    }
    ProtocolProgress at;
    at.stage = stage_;
    at.target_rho = r.target_rho;
    auto report = [&] {
      if (!progress_) return;
      at.step = sim_.step_count();
      at.stage_steps = at.step - step0;
      progress_(at);
    };
    report();
    sim_.set_wall_speed(v);
    // In pieces when someone watches (the same trajectory either way).
    for (std::uint64_t left = lo; left > 0;) {
      const std::uint64_t chunk = progress_ ? std::min(left, progress_every_) : left;
      sim_.run(chunk);
      left -= chunk;
      if (left > 0) report();
    }
    while (sim_.packing_fraction() < r.target_rho) sim_.run(1);
    sim_.set_wall_speed(0);
    r.compression_steps = sim_.step_count() - step0;

    // Relaxation windows.
    const std::uint64_t window = options_.relax_window;
    const std::uint32_t every = options_.ke_sample_interval;
    const auto n = static_cast<Real>(sim_.size());
    std::vector<Real> samples;
    at.relaxing = true;
    for (r.relax_windows = 0; r.relax_windows < options_.max_relax_windows;) {
      samples.clear();
      at.window = r.relax_windows + 1;
      report();
      std::uint64_t left = window, since_report = 0;
      while (left > 0) {
        const std::uint64_t chunk = std::min<std::uint64_t>(every, left);
        sim_.run(chunk);
        left -= chunk;
        samples.push_back(sim_.kinetic_energy());
        since_report += chunk;
        if (progress_ && since_report >= progress_every_ && left > 0) {
          report();
          since_report = 0;
        }
      }
      ++r.relax_windows;
      Real mean = 0;
      for (Real s : samples) mean += s;
      mean /= static_cast<Real>(samples.size());
      Real var = 0;
      for (Real s : samples) var += (s - mean) * (s - mean);
      var /= static_cast<Real>(samples.size());
      r.ke_mean = mean;
      r.ke_std = std::sqrt(var);
      if (r.ke_std <= options_.ke_fluctuation * mean || mean / n <= options_.ke_floor) {
        r.relaxed = true;
        break;
      }
    }
    r.relaxation_steps = sim_.step_count() - step0 - r.compression_steps;
  } catch (const InputError& e) {
    throw InputError("stage " + std::to_string(stage_) + " (rho -> " + std::to_string(r.target_rho) + "): " + e.what());
  } catch (const Error& e) {
    throw Error("stage " + std::to_string(stage_) + " (rho -> " + std::to_string(r.target_rho) + "): " + e.what());
  }
  r.total_steps = sim_.step_count();
  r.rho = sim_.packing_fraction();
  r.kinetic_energy = sim_.kinetic_energy();
  r.network = sim_.snapshot();
  const auto& net = r.network;
  r.contacts = net.contact_count();
  r.wall_contacts = net.wall_contact_count();
  r.mean_contact_number = 2.0 * static_cast<Real>(r.contacts) / static_cast<Real>(sim_.size());
  Real sum = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c) sum += net.force(c);
  r.mean_force = net.contact_count() ? sum / static_cast<Real>(net.contact_count()) : 0;
  std::array<Real, 6> wall_total{};
  for (std::size_t c = 0; c < net.wall_contact_count(); ++c)
    wall_total[static_cast<std::size_t>(net.wall_contact_wall(c))] += net.wall_contact_normal(c);
  Real pressure = 0;
  for (int w = 0; w < 2 * D; ++w) {
    Real area = 1;
    for (int a = 0; a < D; ++a)
      if (a != w / 2) area *= sim_.box_hi()[a] - sim_.box_lo()[a];
    pressure += wall_total[static_cast<std::size_t>(w)] / area;
  }
  r.pressure = pressure / (2 * D);
  ++stage_;
  done_ = r.target_rho >= options_.rho_max || r.mean_force > options_.mean_force_cap;
  r.last = done_;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {
constexpr char kProtocolMagic[8] = {'F', 'N', 'D', 'E', 'M', 'P', 'R', '1'};
}

template <int D>
void CompressionProtocol<D>::set_progress(std::function<void(const ProtocolProgress&)> report,
                                          std::uint64_t every_steps) {
  if (report && every_steps == 0) throw InputError("progress reports every 0 steps; must be at least 1");
  progress_ = std::move(report);
  progress_every_ = every_steps;
}

template <int D>
void CompressionProtocol<D>::save(std::ostream& out) const {
  out.write(kProtocolMagic, sizeof kProtocolMagic);
  const std::uint64_t stage = stage_;
  const std::uint8_t done = done_;
  out.write(reinterpret_cast<const char*>(&first_index_), sizeof first_index_);
  out.write(reinterpret_cast<const char*>(&stage), sizeof stage);
  out.write(reinterpret_cast<const char*>(&done), sizeof done);
  sim_.save_state(out);
  if (!out) throw Error("could not write the protocol checkpoint");
}

template <int D>
void CompressionProtocol<D>::load(std::istream& in) {
  char magic[sizeof kProtocolMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kProtocolMagic, sizeof magic) != 0)
    throw InputError("not a forcenet compression checkpoint");
  std::int64_t first = 0;
  std::uint64_t stage = 0;
  std::uint8_t done = 0;
  in.read(reinterpret_cast<char*>(&first), sizeof first);
  in.read(reinterpret_cast<char*>(&stage), sizeof stage);
  in.read(reinterpret_cast<char*>(&done), sizeof done);
  if (!in) throw InputError("compression checkpoint is truncated");
  if (first != first_index_) throw InputError("checkpoint was written for a different initial packing");
  sim_.load_state(in);
  stage_ = stage;
  done_ = done != 0;
}

template class CompressionProtocol<2>;
template class CompressionProtocol<3>;

}  // namespace forcenet::dem
