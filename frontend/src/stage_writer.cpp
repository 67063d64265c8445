#include "forcenet/frontend/stage_writer.hpp"

#include <cstdio>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/measures.hpp"

namespace forcenet::frontend {

namespace ft = forcenet::topology;

std::string stage_name(std::size_t stage) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "stage-%03zu", stage);
  return buf;
}

StageTopology stage_topology(const ft::ContactNetwork& net, const ft::PersistenceBackend& backend) {
  StageTopology t;
  if (net.contact_count() == 0) {
    t.error = "no contacts";
    return t;
  }
  try {
    t.result = ft::compute_persistence(net, ft::FiltrationOptions{}, backend);
    for (std::size_t k = 0; k < t.result.diagrams.size() && k < 3; ++k) {
      t.betti[k] = ft::betti_number(t.result.diagrams[k], 0.0);
      t.tp[k] = ft::total_persistence(t.result.diagrams[k]);
    }
    t.ok = true;
  } catch (const InputError& e) {
    t.error = e.what();
  }
  return t;
}

const char* StageWriter::header() {
  return "stage,target_rho,rho,Z,mean_force,pressure,kinetic_energy,contacts,wall_contacts,compression_steps,"
         "relaxation_steps,total_steps,relax_windows,relaxed,wall_seconds,B0,B1,B2,TP0,TP1,TP2\n";
}

std::string StageWriter::row(const dem::StageResult& r, const StageTopology& topo, int dim) {
  char row[640];
  int n = std::snprintf(row, sizeof row, "%zu,%.6f,%.8f,%.6f,%.8g,%.8g,%.8g,%zu,%zu,%llu,%llu,%llu,%u,%d,%.3f",
                        r.stage, r.target_rho, r.rho, r.mean_contact_number, r.mean_force, r.pressure, r.kinetic_energy,
                        r.contacts, r.wall_contacts, static_cast<unsigned long long>(r.compression_steps),
                        static_cast<unsigned long long>(r.relaxation_steps),
                        static_cast<unsigned long long>(r.total_steps), r.relax_windows, r.relaxed ? 1 : 0,
                        r.wall_seconds);
  const auto shown = [&](std::size_t k) { return topo.ok && k < static_cast<std::size_t>(dim); };
  for (std::size_t k = 0; k < 3; ++k)
    n += shown(k) ? std::snprintf(row + n, sizeof row - n, ",%zu", topo.betti[k])
                  : std::snprintf(row + n, sizeof row - n, ",");
  for (std::size_t k = 0; k < 3; ++k)
    n += shown(k) ? std::snprintf(row + n, sizeof row - n, ",%.8g", topo.tp[k])
                  : std::snprintf(row + n, sizeof row - n, ",");
  std::snprintf(row + n, sizeof row - n, "\n");
  return row;
}

std::string StageWriter::provenance(const std::string& preset, const std::string& size, std::uint64_t seed,
                                    const dem::StageResult& r) {
  char text[256];
  std::snprintf(text, sizeof text, "compress-demo %s %s seed %llu stage %zu rho %.6f step %llu", preset.c_str(),
                size.c_str(), static_cast<unsigned long long>(seed), r.stage, r.rho,
                static_cast<unsigned long long>(r.total_steps));
  return text;
}

void StageWriter::write_snapshot(const dem::StageResult& r, const std::string& provenance) const {
  const std::string base = stage_name(r.stage);
  io::write_file_atomically(dir_ / (base + ".contacts"),
                            [&](std::ostream& o) { io::write_contacts(o, r.network, provenance); });
  io::write_file_atomically(dir_ / (base + ".positions"),
                            [&](std::ostream& o) { io::write_positions(o, r.network, provenance); });
}

void StageWriter::write_table() const {
  io::write_file_atomically(dir_ / "stages.csv", [&](std::ostream& o) {
    o << header();
    for (const auto& line : rows_) o << line;
  });
}

}  // namespace forcenet::frontend
