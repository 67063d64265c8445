// Writers of persistence results: forcenet's JSON diagrams (schema in
// docs/formats.md), CSV, and GUDHI's plain "dim birth death" text.
#pragma once

#include <ostream>
#include <string_view>

#include "forcenet/topology/diagram.hpp"

namespace forcenet::io {

enum class DiagramFormat { Json, Csv, Gudhi };

// Throws InputError for an unknown name ("json", "csv", "gudhi").
DiagramFormat parse_diagram_format(std::string_view name);

void write_diagrams(std::ostream& out, const topology::PersistenceResult& result, DiagramFormat format);

}  // namespace forcenet::io
