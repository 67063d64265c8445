// Reader and writer of forcenet's plain contact format and its companion
// positions file (docs/formats.md).
#pragma once

#include <filesystem>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "forcenet/topology/contact_network.hpp"

namespace forcenet::io {

// Reads a contact file, and first its positions file if given (which then
// fixes the set of particles and the dimension). Throws ParseError naming the
// file and line of the first problem.
topology::ContactNetwork read_contact_file(const std::filesystem::path& contacts,
                                           const std::optional<std::filesystem::path>& positions = {});

// The same from streams; `name` is used in error messages.
topology::ContactNetwork read_contacts(std::istream& contacts, const std::string& name,
                                       topology::ContactNetwork network = topology::ContactNetwork{});
topology::ContactNetwork read_positions(std::istream& positions, const std::string& name);

// The companion positions file of a contact file: same path with extension
// ".positions", if such a file exists.
std::optional<std::filesystem::path> companion_positions(const std::filesystem::path& contacts);

// Writes a network in the plain format (contacts; positions only if the network has geometry).
void write_contacts(std::ostream& out, const topology::ContactNetwork& network,
                    const std::string& provenance = {});
void write_positions(std::ostream& out, const topology::ContactNetwork& network,
                     const std::string& provenance = {});

}  // namespace forcenet::io
