#include "forcenet/dem/protocol.hpp"

#include "message_format.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <vector>

#include "forcenet/error.hpp"

namespace forcenet::dem {

namespace {
using detail::number;

constexpr const char* kNoHistory =
    "resumed from a checkpoint without the refinement's state (made with refinement off): no bracket";

std::string where(std::size_t stage, std::size_t sub_stage, Real target) {
  if (sub_stage == 0) return "stage " + std::to_string(stage) + " (rho -> " + std::to_string(target) + "): ";
  return "refinement sub-stage " + std::to_string(sub_stage) + " below stage " + std::to_string(stage) + " (rho -> " +
         std::to_string(target) + "): ";
}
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
  // rho_J to an eighth of a stage (docs/data/README.md, "Refined rho_J").
  p.protocol.refine_step = 0.0025;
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
  if (!(o.refine_step >= 0) || !(o.refine_step < o.delta_rho))
    throw InputError("refine_step = " + number(o.refine_step) + " must lie in [0, delta_rho = " + number(o.delta_rho) +
                     ") (0: no refinement)");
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
  refinement_.step = o.refine_step;
}

template <int D>
Real CompressionProtocol<D>::next_target() const {
  const Real t = static_cast<Real>(first_index_ + static_cast<std::int64_t>(stage_)) * options_.delta_rho;
  return std::min(t, options_.rho_max);
}

template <int D>
StageResult CompressionProtocol<D>::advance(Simulation<D>& sim, Real target, std::size_t stage, std::size_t sub_stage) {
  StageResult r;
  r.stage = stage;
  r.target_rho = target;
  const std::uint64_t step0 = sim.step_count();
  try {
    // Compression: the box shrinks by 2 v dt per axis and step; estimate the
    // steps to the target, then finish one step at a time (round-off).
    const Real v = options_.wall_speed, dt = sim.options().dt;
    const Real target_volume = sim.particle_volume() / r.target_rho;
    std::uint64_t lo = 0, hi = 1;
    auto volume_after = [&](std::uint64_t k) {
      Real vol = 1;
      for (int a = 0; a < D; ++a) vol *= std::max<Real>(0, sim.box_hi()[a] - sim.box_lo()[a] - 2 * v * dt * static_cast<Real>(k));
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
    at.stage = stage;
    at.sub_stage = sub_stage;
    at.target_rho = r.target_rho;
    auto report = [&] {
      if (!progress_) return;
      at.step = sim.step_count();
      at.stage_steps = at.step - step0;
      at.rho = sim.packing_fraction();
      progress_(at);
    };
    report();
    sim.set_wall_speed(v);
    // In pieces when someone watches (the same trajectory either way).
    for (std::uint64_t left = lo; left > 0;) {
      const std::uint64_t chunk = progress_ ? std::min(left, progress_every_) : left;
      sim.run(chunk);
      left -= chunk;
      if (left > 0) report();
    }
    while (sim.packing_fraction() < r.target_rho) sim.run(1);
    sim.set_wall_speed(0);
    r.compression_steps = sim.step_count() - step0;

    // Relaxation windows.
    const std::uint64_t window = options_.relax_window;
    const std::uint32_t every = options_.ke_sample_interval;
    const auto n = static_cast<Real>(sim.size());
    std::vector<Real> samples;
    at.relaxing = true;
    for (r.relax_windows = 0; r.relax_windows < options_.max_relax_windows;) {
      samples.clear();
      at.window = r.relax_windows + 1;
      report();
      std::uint64_t left = window, since_report = 0;
      while (left > 0) {
        const std::uint64_t chunk = std::min<std::uint64_t>(every, left);
        sim.run(chunk);
        left -= chunk;
        samples.push_back(sim.kinetic_energy());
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
    r.relaxation_steps = sim.step_count() - step0 - r.compression_steps;
  } catch (const InputError& e) {
    throw InputError(where(stage, sub_stage, r.target_rho) + e.what());
  } catch (const Error& e) {
    throw Error(where(stage, sub_stage, r.target_rho) + e.what());
  }
  r.total_steps = sim.step_count();
  r.rho = sim.packing_fraction();
  r.kinetic_energy = sim.kinetic_energy();
  r.network = sim.snapshot();
  const auto& net = r.network;
  r.contacts = net.contact_count();
  r.wall_contacts = net.wall_contact_count();
  r.mean_contact_number = 2.0 * static_cast<Real>(r.contacts) / static_cast<Real>(sim.size());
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
      if (a != w / 2) area *= sim.box_hi()[a] - sim.box_lo()[a];
    pressure += wall_total[static_cast<std::size_t>(w)] / area;
  }
  r.pressure = pressure / (2 * D);
  return r;
}

template <int D>
StageResult CompressionProtocol<D>::run_stage() {
  if (done_) throw Error("the protocol has finished");
  const auto start = std::chrono::steady_clock::now();
  const bool watch = options_.refine_step > 0 && history_;
  // The state at this stage's start is the previous stage's: kept while this
  // pair of stages may turn out to be the bracket.
  std::string start_state;
  if (watch && has_prev_) {
    std::ostringstream o;
    sim_.save_state(o);
    start_state = o.str();
  }
  StageResult r = advance(sim_, next_target(), stage_, 0);
  ++stage_;
  done_ = r.target_rho >= options_.rho_max || r.mean_force > options_.mean_force_cap;
  r.last = done_;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (watch) {
    if (has_prev_ && r.rho > prev_rho_) {
      const Real slope = (r.mean_contact_number - prev_z_) / (r.rho - prev_rho_);
      if (slope > best_slope_) {
        best_slope_ = slope;
        best_state_ = std::move(start_state);
        Refinement& f = refinement_;
        f.bracketed = true;
        f.lo_stage = r.stage - 1;
        f.hi_stage = r.stage;
        f.lo_target = prev_target_;
        f.hi_target = r.target_rho;
        f.lo_rho = prev_rho_;
        f.hi_rho = r.rho;
        f.lo_z = prev_z_;
        f.hi_z = r.mean_contact_number;
        f.z_half = 0.5 * (f.lo_z + f.hi_z);
      }
    }
    has_prev_ = true;
    prev_target_ = r.target_rho;
    prev_rho_ = r.rho;
    prev_z_ = r.mean_contact_number;
  }
  if (done_ && options_.refine_step > 0) refine();
  return r;
}

template <int D>
void CompressionProtocol<D>::refine_stopped() {
  if (options_.refine_step > 0 && !done_) refine();
}

template <int D>
void CompressionProtocol<D>::refine() {
  Refinement& f = refinement_;
  if (f.done) return;
  if (!history_) {
    f.note = kNoHistory;
    return;
  }
  if (!f.bracketed) {
    f.note = "Z_all never rose between two consecutive stages: no bracket";
    return;
  }
  // Copies of the simulation, set to the bracket's lower end: the main
  // simulation is only read.
  auto branch_at_lower_end = [&] {
    Simulation<D> branch = sim_;
    std::istringstream in(best_state_);
    branch.load_state(in);
    return branch;
  };
  auto measure = [&](Simulation<D>& branch, Real target, std::size_t j, bool probe) {
    const auto t0 = std::chrono::steady_clock::now();
    const StageResult s = advance(branch, target, f.hi_stage, j);
    SubStageResult x;
    x.sub_stage = j;
    x.probe = probe;
    x.target_rho = s.target_rho;
    x.rho = s.rho;
    x.compression_steps = s.compression_steps;
    x.relaxation_steps = s.relaxation_steps;
    x.total_steps = s.total_steps;
    x.relax_windows = s.relax_windows;
    x.relaxed = s.relaxed;
    x.kinetic_energy = s.kinetic_energy;
    x.contacts = s.contacts;
    x.wall_contacts = s.wall_contacts;
    x.mean_contact_number = s.mean_contact_number;
    x.mean_force = s.mean_force;
    x.pressure = s.pressure;
    x.jammed = s.mean_contact_number >= f.z_half;
    x.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    f.sub_stages.push_back(x);
    return x;
  };
  const Real step = options_.refine_step;
  const auto count = static_cast<std::size_t>(std::ceil((f.hi_target - f.lo_target) / step - 1e-9));
  f.refined_lo = f.lo_rho;
  f.refined_hi = f.hi_rho;
  f.fine_lo = f.lo_rho;
  f.fine_hi = f.hi_rho;
  try {
    // Probes: bisection over j in (0, count); j = 0 is the lower stage
    // (unjammed), j = count the upper one (jammed).
    for (std::size_t lo = 0, hi = count; hi - lo > 1;) {
      const std::size_t mid = lo + (hi - lo) / 2;
      Simulation<D> branch = branch_at_lower_end();
      const SubStageResult x = measure(branch, f.lo_target + static_cast<Real>(mid) * step, mid, true);
      if (x.jammed) {
        hi = mid;
        f.refined_hi = x.rho;
      } else {
        lo = mid;
        f.refined_lo = x.rho;
      }
    }
    // Steps: one after the other, to the first jammed, at most one stage
    // spacing past the upper stage and never past rho_max.
    Simulation<D> branch = branch_at_lower_end();
    const Real last_target = std::min(f.hi_target + (f.hi_target - f.lo_target), options_.rho_max);
    for (std::size_t j = 1;; ++j) {
      const Real target = std::min(j == count ? f.hi_target : f.lo_target + static_cast<Real>(j) * step, last_target);
      const SubStageResult x = measure(branch, target, j, false);
      if (x.jammed) {
        f.fine_jammed = true;
        f.fine_hi = x.rho;
        break;
      }
      f.fine_lo = x.rho;
      if (target >= last_target) break;
    }
    if (!f.fine_jammed)
      f.note = "the steps of " + number(step) + " are still unjammed at rho = " + number(f.fine_lo) +
               ", one stage spacing past the upper stage (or at rho_max)";
  } catch (const Error& e) {
    // A failed branch leaves the main run alone; what was measured stands.
    f.note = std::string("a sub-stage failed: ") + e.what();
  }
  f.done = true;
  best_state_.clear();
  best_state_.shrink_to_fit();
}

std::string refinement_csv(const Refinement& f) {
  std::string out =
      "sub_stage,kind,target_rho,rho,Z,jammed,mean_force,pressure,kinetic_energy,contacts,wall_contacts,"
      "compression_steps,relaxation_steps,total_steps,relax_windows,relaxed,wall_seconds,refine_step,lo_stage,"
      "hi_stage,lo_rho,hi_rho,lo_Z,hi_Z,Z_half,refined_lo,refined_hi,rho_J,fine_jammed,fine_lo,fine_hi,fine_rho_J\n";
  char buf[1024];
  for (const auto& x : f.sub_stages) {
    char fine[96] = ",", seconds[32] = "";
    if (f.fine_jammed) std::snprintf(fine, sizeof fine, "%.8f,%.8f", f.fine_hi, f.fine_rho_j());
    if (std::isfinite(x.wall_seconds)) std::snprintf(seconds, sizeof seconds, "%.3f", x.wall_seconds);
    std::snprintf(buf, sizeof buf,
                  "%zu,%s,%.6f,%.8f,%.6f,%d,%.8g,%.8g,%.8g,%zu,%zu,%llu,%llu,%llu,%u,%d,%s,%.6g,%zu,%zu,%.8f,%.8f,"
                  "%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,%d,%.8f,%s\n",
                  x.sub_stage, x.probe ? "probe" : "step", x.target_rho, x.rho, x.mean_contact_number,
                  x.jammed ? 1 : 0, x.mean_force, x.pressure, x.kinetic_energy, x.contacts, x.wall_contacts,
                  static_cast<unsigned long long>(x.compression_steps),
                  static_cast<unsigned long long>(x.relaxation_steps), static_cast<unsigned long long>(x.total_steps),
                  x.relax_windows, x.relaxed ? 1 : 0, seconds, f.step, f.lo_stage, f.hi_stage, f.lo_rho,
                  f.hi_rho, f.lo_z, f.hi_z, f.z_half, f.refined_lo, f.refined_hi, f.rho_j(), f.fine_jammed ? 1 : 0,
                  f.fine_lo, fine);
    out += buf;
  }
  return out;
}

namespace {
constexpr char kProtocolMagic[8] = {'F', 'N', 'D', 'E', 'M', 'P', 'R', '1'};
constexpr char kRefineMagic[8] = {'F', 'N', 'R', 'E', 'F', 'I', 'N', '3'};

template <class T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_flag(std::ostream& out, bool b) { put(out, static_cast<std::uint8_t>(b ? 1 : 0)); }
void put_size(std::ostream& out, std::size_t n) { put(out, static_cast<std::uint64_t>(n)); }
void put_text(std::ostream& out, const std::string& s) {
  put_size(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

template <class T>
void get(std::istream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) throw InputError("compression checkpoint: the refinement block is truncated");
}
bool get_flag(std::istream& in) {
  std::uint8_t b = 0;
  get(in, b);
  if (b > 1) throw InputError("compression checkpoint: the refinement block is corrupt (a flag)");
  return b != 0;
}
std::size_t get_size(std::istream& in, std::uint64_t limit) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > limit) throw InputError("compression checkpoint: the refinement block is corrupt (a count)");
  return static_cast<std::size_t>(n);
}
std::string get_text(std::istream& in, std::uint64_t limit) {
  std::string s(get_size(in, limit), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  if (!in) throw InputError("compression checkpoint: the refinement block is truncated");
  return s;
}
}  // namespace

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
  if (options_.refine_step > 0) {
    out.write(kRefineMagic, sizeof kRefineMagic);
    put_flag(out, history_);
    put_flag(out, has_prev_);
    put(out, prev_target_);
    put(out, prev_rho_);
    put(out, prev_z_);
    put(out, best_slope_);
    put_text(out, best_state_);
    const Refinement& f = refinement_;
    put(out, f.step);
    put_flag(out, f.bracketed);
    put_size(out, f.lo_stage);
    put_size(out, f.hi_stage);
    for (Real v : {f.lo_target, f.hi_target, f.lo_rho, f.hi_rho, f.lo_z, f.hi_z, f.z_half, f.refined_lo, f.refined_hi})
      put(out, v);
    put_flag(out, f.done);
    put_flag(out, f.fine_jammed);
    put(out, f.fine_lo);
    put(out, f.fine_hi);
    put_text(out, f.note);
    put_size(out, f.sub_stages.size());
    for (const auto& x : f.sub_stages) {
      put_size(out, x.sub_stage);
      put_flag(out, x.probe);
      put(out, x.target_rho);
      put(out, x.rho);
      put(out, x.compression_steps);
      put(out, x.relaxation_steps);
      put(out, x.total_steps);
      put(out, x.relax_windows);
      put_flag(out, x.relaxed);
      put(out, x.kinetic_energy);
      put_size(out, x.contacts);
      put_size(out, x.wall_contacts);
      put(out, x.mean_contact_number);
      put(out, x.mean_force);
      put(out, x.pressure);
      put_flag(out, x.jammed);
      // Not the seconds: the checkpoint's bytes depend on the input and seed alone.
    }
  }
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
  if (options_.refine_step <= 0) return;  // a refinement block, if any, is not read
  refinement_ = Refinement{};
  refinement_.step = options_.refine_step;
  best_state_.clear();
  best_slope_ = 0;
  has_prev_ = false;
  if (in.peek() == std::char_traits<char>::eof()) {
    // Made with refinement off: the stages before it were not watched.
    history_ = stage_ == 0;
    refinement_.watched = history_;
    if (!history_) refinement_.note = kNoHistory;
    in.clear();
    return;
  }
  char tag[sizeof kRefineMagic];
  in.read(tag, sizeof tag);
  if (!in || std::memcmp(tag, kRefineMagic, sizeof tag) != 0)
    throw InputError("compression checkpoint: unexpected bytes after the simulation state (not a refinement block)");
  constexpr std::uint64_t kMaxText = std::uint64_t{1} << 34, kMaxCount = std::uint64_t{1} << 20;
  history_ = get_flag(in);
  has_prev_ = get_flag(in);
  get(in, prev_target_);
  get(in, prev_rho_);
  get(in, prev_z_);
  get(in, best_slope_);
  best_state_ = get_text(in, kMaxText);
  Refinement& f = refinement_;
  Real recorded_step = 0;
  get(in, recorded_step);
  f.bracketed = get_flag(in);
  f.lo_stage = get_size(in, kMaxCount);
  f.hi_stage = get_size(in, kMaxCount);
  for (Real* v : {&f.lo_target, &f.hi_target, &f.lo_rho, &f.hi_rho, &f.lo_z, &f.hi_z, &f.z_half, &f.refined_lo,
                  &f.refined_hi})
    get(in, *v);
  f.done = get_flag(in);
  f.fine_jammed = get_flag(in);
  get(in, f.fine_lo);
  get(in, f.fine_hi);
  f.note = get_text(in, kMaxCount);
  f.sub_stages.resize(get_size(in, kMaxCount));
  for (auto& x : f.sub_stages) {
    x.sub_stage = get_size(in, kMaxCount);
    x.probe = get_flag(in);
    get(in, x.target_rho);
    get(in, x.rho);
    get(in, x.compression_steps);
    get(in, x.relaxation_steps);
    get(in, x.total_steps);
    get(in, x.relax_windows);
    x.relaxed = get_flag(in);
    get(in, x.kinetic_energy);
    x.contacts = get_size(in, std::numeric_limits<std::uint64_t>::max());
    x.wall_contacts = get_size(in, std::numeric_limits<std::uint64_t>::max());
    get(in, x.mean_contact_number);
    get(in, x.mean_force);
    get(in, x.pressure);
    x.jammed = get_flag(in);
    x.wall_seconds = std::numeric_limits<double>::quiet_NaN();  // not kept (see save)
  }
  // Sub-stages still to run use this run's step; those run keep theirs.
  f.step = f.done ? recorded_step : options_.refine_step;
  f.watched = history_;
  if (!history_) f.note = kNoHistory;
  if (f.bracketed && !f.done && best_state_.empty() && history_)
    throw InputError("compression checkpoint: the refinement block has a bracket but not its state");
}

template class CompressionProtocol<2>;
template class CompressionProtocol<3>;

}  // namespace forcenet::dem
