#include "forcenet/dem/run_setup.hpp"

#include <cmath>
#include <cstdio>

#include "forcenet/error.hpp"

namespace forcenet::dem {

RunSetup make_run_setup(const RunOptions& o, std::uint64_t seed) {
  RunSetup s;
  Preset& preset = s.preset;
  preset = make_preset(o.preset, o.size, seed);
  if (!o.integrator.empty()) preset.integrator = parse_integrator(o.integrator);
  if (o.dt != 0) preset.dt = o.dt;
  if (o.relax_window != 0) preset.protocol.relax_window = o.relax_window;
  if (o.rho_max != 0) preset.protocol.rho_max = o.rho_max;
  if (o.mean_force_cap != 0) preset.protocol.mean_force_cap = o.mean_force_cap;
  preset.model.restitution = o.restitution;
  preset.model.mu = o.mu;
  const ZeroForceRule rule = o.rule.empty() ? preset.model.rule : parse_rule(o.rule);
  if (rule == ZeroForceRule::None)
    throw InputError("zero-force rule: 'none' is only for the collision solver; use attractive or literal");
  if (o.tangential_damping >= 0 || !std::isfinite(o.tangential_damping)) {
    if (!std::isfinite(o.tangential_damping))
      throw InputError("tangential damping: gamma_t / gamma_n = " + std::to_string(o.tangential_damping) +
                       " must be a finite number >= 0");
    preset.model.gammat_over_gamman = o.tangential_damping;
  }
  if (!(o.wall_speed_factor > 0) || !std::isfinite(o.wall_speed_factor))
    throw InputError("wall speed factor = " + std::to_string(o.wall_speed_factor) + " must be finite and > 0");
  // Times 1 is exact: the default keeps the preset's v0 to the bit.
  preset.protocol.wall_speed *= o.wall_speed_factor;
  if (!o.start.empty()) preset.packing.start = parse_start(o.start);
  s.units = make_units(MaterialParameters{}, preset.law);
  s.sim.model = make_contact_model(preset.model, s.units);
  // The rule changes alone: gamma_n stays the one calibrated under the
  // preset's (attractive) rule at the same e, which the literal rule could not
  // reach (docs/dem.md, "Sensitivity options").
  s.sim.model.rule = rule;
  s.sim.integrator = preset.integrator;
  s.sim.dt = preset.dt;
  if (o.damping_limit >= 0) s.sim.damping_limit = o.damping_limit;
  s.sim.wall_friction = o.wall_friction;
  s.sim.threads = o.threads;
  s.sim.model.spring_at_cap = o.spring_at_cap.empty() ? SpringAtCap::Rescale : parse_spring_at_cap(o.spring_at_cap);
  s.sim.model.slip = o.slip_velocity.empty() ? SlipVelocity::Full : parse_slip_velocity(o.slip_velocity);
  if (!o.wall_material.empty() && o.wall_material != "particle") {
    // The wall law of that material (calibrated as the pair law, under the
    // preset's rule), then the run's rule and readings, as for the pairs.
    ContactModel w = make_wall_contact_model(preset.model, s.units, MaterialParameters{},
                                             parse_wall_material(o.wall_material));
    w.rule = s.sim.model.rule;
    w.spring_at_cap = s.sim.model.spring_at_cap;
    w.slip = s.sim.model.slip;
    s.sim.wall_model = w;
  }
  return s;
}

namespace {

std::string sensitivity_lines(const Preset& p, const SimulationOptions& so) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "restitution = %.17g\nwall_friction = %s\nstart = %s\n", p.model.restitution,
                so.wall_friction ? "on" : "off", start_name(p.packing.start).c_str());
  return buf;
}

// The readings of the contact law, newest: a line each only when it is not
// the default (so default runs keep the run.txt they always had, and one of
// another reading never matches a default run's).
std::string reading_lines(const SimulationOptions& so) {
  std::string out;
  if (so.model.spring_at_cap != SpringAtCap::Rescale)
    out += "spring_at_cap = " + spring_at_cap_name(so.model.spring_at_cap) + "\n";
  if (so.model.slip != SlipVelocity::Full) out += "slip_velocity = " + slip_velocity_name(so.model.slip) + "\n";
  if (so.wall_model) {
    const ContactModel& w = *so.wall_model;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "wall_model = own\nwall_k_n = %.17g\nwall_gamma_n = %.17g\nwall_k_t = %.17g\nwall_gamma_t = %.17g\n"
                  "wall_mu = %.17g\n",
                  w.k_n, w.gamma_n, w.k_t, w.gamma_t, w.mu);
    out += buf;
    if (w.spring_at_cap != so.model.spring_at_cap)
      out += "wall_spring_at_cap = " + spring_at_cap_name(w.spring_at_cap) + "\n";
    if (w.slip != so.model.slip) out += "wall_slip_velocity = " + slip_velocity_name(w.slip) + "\n";
  }
  return out;
}

}  // namespace

std::string run_fingerprint(const Preset& p, const SimulationOptions& so) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "preset = %s\nsize = %s\nseed = %llu\nintegrator = %s\ndt = %.17g\nlaw = %s\nrule = %s\n"
                "k_n = %.17g\ngamma_n = %.17g\nk_t = %.17g\ngamma_t = %.17g\nmu = %.17g\ndamping_limit = %.17g\n"
                "count = %zu\nbox_side = %.17g\nrelax_window = %llu\nke_sample_interval = %u\nrho_max = %.17g\n"
                "delta_rho = %.17g\nwall_speed = %.17g\nmean_force_cap = %.17g\n",
                p.name.c_str(), p.size.c_str(), static_cast<unsigned long long>(p.packing.seed),
                integrator_name(so.integrator).c_str(), so.dt, law_name(so.model.law).c_str(),
                rule_name(so.model.rule).c_str(), so.model.k_n, so.model.gamma_n, so.model.k_t, so.model.gamma_t,
                so.model.mu, so.damping_limit, p.packing.count, p.packing.box_side,
                static_cast<unsigned long long>(p.protocol.relax_window), p.protocol.ke_sample_interval,
                p.protocol.rho_max, p.protocol.delta_rho, p.protocol.wall_speed, p.protocol.mean_force_cap);
  // The sensitivity knobs (newer than the lines above, which stay as they were).
  return std::string(buf) + sensitivity_lines(p, so) + reading_lines(so);
}

bool fingerprint_matches(const std::string& recorded, const std::string& now, const Preset& preset,
                         const SimulationOptions& sim) {
  if (recorded == now) return true;
  const std::string knobs = sensitivity_lines(preset, sim);
  const bool defaults = sim.wall_friction && preset.packing.start == StartKind::Grid;
  return defaults && now.size() > knobs.size() && now.compare(now.size() - knobs.size(), knobs.size(), knobs) == 0 &&
         recorded == now.substr(0, now.size() - knobs.size());
}

bool fingerprint_matches(const std::string& recorded, const Preset& preset, const SimulationOptions& sim) {
  return fingerprint_matches(recorded, run_fingerprint(preset, sim), preset, sim);
}

}  // namespace forcenet::dem
