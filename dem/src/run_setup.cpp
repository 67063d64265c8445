#include "forcenet/dem/run_setup.hpp"

#include <cstdio>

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
  s.units = make_units(MaterialParameters{}, preset.law);
  s.sim.model = make_contact_model(preset.model, s.units);
  s.sim.integrator = preset.integrator;
  s.sim.dt = preset.dt;
  if (o.damping_limit >= 0) s.sim.damping_limit = o.damping_limit;
  return s;
}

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
  return buf;
}

}  // namespace forcenet::dem
