#include "demo.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "forcenet/error.hpp"

namespace compress_demo {

Setup make_setup(const Config& cfg, std::uint64_t seed) {
  Setup s;
  dem::Preset& preset = s.preset;
  preset = dem::make_preset(cfg.preset, cfg.size, seed);
  if (!cfg.integrator.empty()) preset.integrator = dem::parse_integrator(cfg.integrator);
  if (cfg.dt != 0) preset.dt = cfg.dt;
  if (cfg.relax_window != 0) preset.protocol.relax_window = cfg.relax_window;
  if (cfg.rho_max != 0) preset.protocol.rho_max = cfg.rho_max;
  if (cfg.mean_force_cap != 0) preset.protocol.mean_force_cap = cfg.mean_force_cap;
  preset.model.restitution = cfg.restitution;
  preset.model.mu = cfg.mu;
  s.units = dem::make_units(dem::MaterialParameters{}, preset.law);
  s.sim.model = dem::make_contact_model(preset.model, s.units);
  s.sim.integrator = preset.integrator;
  s.sim.dt = preset.dt;
  if (cfg.damping_limit >= 0) s.sim.damping_limit = cfg.damping_limit;
  return s;
}

std::string fingerprint(const dem::Preset& p, const dem::SimulationOptions& so) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "preset = %s\nsize = %s\nseed = %llu\nintegrator = %s\ndt = %.17g\nlaw = %s\nrule = %s\n"
                "k_n = %.17g\ngamma_n = %.17g\nk_t = %.17g\ngamma_t = %.17g\nmu = %.17g\ndamping_limit = %.17g\n"
                "count = %zu\nbox_side = %.17g\nrelax_window = %llu\nke_sample_interval = %u\nrho_max = %.17g\n"
                "delta_rho = %.17g\nwall_speed = %.17g\nmean_force_cap = %.17g\n",
                p.name.c_str(), p.size.c_str(), static_cast<unsigned long long>(p.packing.seed),
                dem::integrator_name(so.integrator).c_str(), so.dt, dem::law_name(so.model.law).c_str(),
                dem::rule_name(so.model.rule).c_str(), so.model.k_n, so.model.gamma_n, so.model.k_t,
                so.model.gamma_t, so.model.mu, so.damping_limit, p.packing.count, p.packing.box_side,
                static_cast<unsigned long long>(p.protocol.relax_window), p.protocol.ke_sample_interval,
                p.protocol.rho_max, p.protocol.delta_rho, p.protocol.wall_speed, p.protocol.mean_force_cap);
  return buf;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw forcenet::InputError(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string stage_name(std::size_t stage) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "stage-%03zu", stage);
  return buf;
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> single_run_arguments(const Config& cfg) {
  std::vector<std::string> a{"--preset", cfg.preset, "--size", cfg.size};
  if (!cfg.integrator.empty()) a.insert(a.end(), {"--integrator", cfg.integrator});
  if (cfg.dt != 0) a.insert(a.end(), {"--dt", exact(cfg.dt)});
  a.insert(a.end(), {"--restitution", exact(cfg.restitution), "--mu", exact(cfg.mu)});
  if (cfg.relax_window != 0) a.insert(a.end(), {"--relax-window", std::to_string(cfg.relax_window)});
  if (cfg.rho_max != 0) a.insert(a.end(), {"--rho-max", exact(cfg.rho_max)});
  if (cfg.mean_force_cap != 0) a.insert(a.end(), {"--mean-force-cap", exact(cfg.mean_force_cap)});
  if (cfg.damping_limit >= 0) a.insert(a.end(), {"--damping-limit", exact(cfg.damping_limit)});
  if (!cfg.topology) a.push_back("--no-topology");
  if (cfg.stop_after != 0) a.insert(a.end(), {"--stop-after", std::to_string(cfg.stop_after)});
  return a;
}

}  // namespace compress_demo
