#include "forcenet/io/diagram_file.hpp"

#include <charconv>
#include <nlohmann/json.hpp>
#include <string>

#include "forcenet/error.hpp"

namespace forcenet::io {

DiagramFormat parse_diagram_format(std::string_view name) {
  if (name == "json") return DiagramFormat::Json;
  if (name == "csv") return DiagramFormat::Csv;
  if (name == "gudhi") return DiagramFormat::Gudhi;
  throw InputError("unknown diagram format '" + std::string(name) + "' (json, csv or gudhi)");
}

namespace {

std::string number(double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round-trip form
  (void)ec;
  return std::string(buffer, end);
}

void write_json(std::ostream& out, const topology::PersistenceResult& r) {
  nlohmann::ordered_json j;
  j["format"] = "forcenet-diagrams";
  j["version"] = 1;
  j["normalization"] = r.normalization == topology::Normalization::Mean ? "mean" : "none";
  j["mean_force"] = r.mean_force;
  j["particles"] = r.particles;
  j["contacts"] = r.contacts;
  j["dim"] = r.dim;
  j["backend"] = r.backend;
  auto& diagrams = j["diagrams"] = nlohmann::ordered_json::array();
  for (const auto& d : r.diagrams) {
    nlohmann::ordered_json dj;
    dj["dim"] = d.dim;
    auto& pairs = dj["pairs"] = nlohmann::ordered_json::array();
    for (const auto& p : d.pairs) pairs.push_back({p.birth, p.death});
    dj["essential"] = d.essential;
    diagrams.push_back(std::move(dj));
  }
  out << j.dump() << '\n';
}

void write_csv(std::ostream& out, const topology::PersistenceResult& r) {
  out << "dim,birth,death\n";
  for (const auto& d : r.diagrams) {
    for (const auto& p : d.pairs) out << d.dim << ',' << number(p.birth) << ',' << number(p.death) << '\n';
    for (double b : d.essential) out << d.dim << ',' << number(b) << ",inf\n";
  }
}

void write_gudhi(std::ostream& out, const topology::PersistenceResult& r) {
  for (const auto& d : r.diagrams) {
    for (const auto& p : d.pairs) out << d.dim << ' ' << number(p.birth) << ' ' << number(p.death) << '\n';
    for (double b : d.essential) out << d.dim << ' ' << number(b) << " inf\n";
  }
}

}  // namespace

void write_diagrams(std::ostream& out, const topology::PersistenceResult& result, DiagramFormat format) {
  switch (format) {
    case DiagramFormat::Json: write_json(out, result); break;
    case DiagramFormat::Csv: write_csv(out, result); break;
    case DiagramFormat::Gudhi: write_gudhi(out, result); break;
  }
}

}  // namespace forcenet::io
