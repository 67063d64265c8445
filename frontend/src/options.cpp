#include "forcenet/frontend/options.hpp"

#include "forcenet/error.hpp"
#include "forcenet/io/mercury.hpp"
#include "forcenet/topology/resources.hpp"

namespace forcenet::frontend {

namespace ft = forcenet::topology;

std::string option_name(const std::string& key, Naming naming) {
  if (naming == Naming::Python) return key;
  std::string name = "--" + key;
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

const std::string& one_of(const std::string& key, const std::string& value, const std::vector<std::string>& allowed,
                          Naming naming) {
  std::string list;
  for (const auto& a : allowed) {
    if (value == a) return value;
    list += (list.empty() ? "" : ", ") + a;
  }
  throw InputError(option_name(key, naming) + ": '" + value + "' is not one of " + list);
}

namespace {

void check_dim(int dim, Naming naming) {
  if (dim != 0 && dim != 2 && dim != 3)
    throw InputError(option_name("dim", naming) + " must be 2 or 3, got " + std::to_string(dim));
}

ft::Wall wall_named(const std::string& name, const std::string& option) {
  if (auto w = ft::parse_wall(name)) return *w;
  throw InputError(option + ": unknown wall name '" + name + "' (walls are x- x+ y- y+ z- z+)");
}

}  // namespace

ft::FiltrationOptions filtration_options(const FiltrationChoice& c, Naming naming) {
  ft::FiltrationOptions f;
  f.normalize = one_of("normalize", c.normalize, choices::normalize, naming) == "none" ? ft::Normalization::None
                                                                                     : ft::Normalization::Mean;
  f.rattlers = one_of("rattlers", c.rattlers, choices::rattlers, naming) == "keep" ? ft::RattlerPolicy::Keep
                                                                                    : ft::RattlerPolicy::Remove;
  f.three_cycles = one_of("three_cycles", c.three_cycles, choices::three_cycles, naming) == "keep" ? ft::ThreeCycles::Keep
                                                                                              : ft::ThreeCycles::Fill;
  check_dim(c.dim, naming);
  f.dim = c.dim;
  if (c.max_hom && (*c.max_hom < 0 || *c.max_hom > 3))
    throw InputError(option_name("max_hom", naming) + " must be between 0 and 3, got " + std::to_string(*c.max_hom));
  f.max_hom = c.max_hom.value_or(-1);
  if (c.max_simplex_dim && (*c.max_simplex_dim < 0 || *c.max_simplex_dim > 4))
    throw InputError(option_name("max_simplex_dim", naming) + " must be between 0 and 4, got " +
                     std::to_string(*c.max_simplex_dim));
  f.max_simplex_dim = c.max_simplex_dim.value_or(0);
  f.memory_budget = ft::parse_memory_size(c.memory_budget);
  return f;
}

ft::StatsOptions stats_options(const FiltrationChoice& c, const std::string& walls, Naming naming) {
  ft::StatsOptions o;
  o.filtration = filtration_options(c, naming);
  o.walls = one_of("walls", walls, choices::walls, naming) == "any" ? ft::WallRule::Any : ft::WallRule::Threshold;
  return o;
}

std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(option + ": expected WALL=VALUE, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

io::SourceOptions source_options(const SourceChoice& c, Naming naming) {
  io::SourceOptions s;
  if (c.positions) s.positions = *c.positions;
  s.no_positions = c.no_positions;
  if (c.atoms) s.atoms = *c.atoms;
  auto& local = s.lammps.local;
  local.id1 = c.lammps_id1;
  local.id2 = c.lammps_id2;
  local.force = c.lammps_force;
  local.normal = c.lammps_normal;
  local.tangential = c.lammps_tangential;
  const std::string lammps_wall = option_name("lammps_wall", naming), fstat_wall = option_name("fstat_wall", naming);
  for (const auto& [wall, fix] : c.lammps_walls) s.lammps.atoms.walls.push_back({wall_named(wall, lammps_wall), fix});
  for (const auto& [wall, j] : c.fstat_walls)
    s.fstat.walls.emplace_back(io::parse_fstat_wall_index(j, fstat_wall), wall_named(wall, fstat_wall));
  s.fstat.normal = io::parse_fstat_normal(c.fstat_normal, option_name("fstat_normal", naming));
  s.fstat.keep_noncontact = io::parse_fstat_noncontact(c.fstat_noncontact, option_name("fstat_noncontact", naming));
  check_dim(c.dim, naming);
  s.lammps.dim = c.dim;
  s.fstat.dim = c.dim;
  return s;
}

}  // namespace forcenet::frontend
