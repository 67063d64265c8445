// libFuzzer harness: the positions-file reader, then the contact reader on
// the same bytes with those positions fixing the particle set.
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using forcenet::fuzz::check;
  const std::string text(forcenet::fuzz::as_text(data, size));
  try {
    std::istringstream in(text);
    auto net = forcenet::io::read_positions(in, "fuzz.positions");
    check(net.has_geometry(), "positions: a parsed file has geometry");
    check(net.dim() == 2 || net.dim() == 3, "positions: dimension");
    for (std::size_t p = 0; p < net.particle_count(); ++p)
      check(net.radius(static_cast<forcenet::ParticleIndex>(p)) > 0, "positions: radius > 0");
    std::istringstream again(text);
    (void)forcenet::io::read_contacts(again, "fuzz.contacts", std::move(net));
  } catch (const forcenet::Error&) {
  }
  return 0;
}
