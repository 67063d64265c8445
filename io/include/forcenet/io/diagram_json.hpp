// Reader of forcenet's own persistence-diagram JSON (the output of
// `pd-tool diagrams --format json`, schema in docs/formats.md), so that
// diagrams computed once can be compared, plotted or located later.
#pragma once

#include <filesystem>
#include <istream>
#include <string>

#include "forcenet/topology/diagram.hpp"

namespace forcenet::io {

// Reads and validates a diagram file. Throws ParseError naming the file, and
// the line for a JSON syntax error or the JSON path of the offending value
// (e.g. "diagrams[1].pairs[3]") for a schema error. Fields of the result that
// the file does not carry keep their defaults.
topology::PersistenceResult read_diagram_json(const std::filesystem::path& path);
topology::PersistenceResult read_diagram_json(std::istream& in, const std::string& name);

// True if the file's first non-blank character is '{' (a JSON object), which
// no contact file can start with. Throws ParseError if it cannot be opened.
bool is_json_file(const std::filesystem::path& path);

}  // namespace forcenet::io
