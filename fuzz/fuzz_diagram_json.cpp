// libFuzzer harness: forcenet's diagram JSON reader. A file that validates is
// written back as JSON and must read back to the same diagrams.
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using forcenet::fuzz::check;
  std::istringstream in{std::string(forcenet::fuzz::as_text(data, size))};
  try {
    const auto r = forcenet::io::read_diagram_json(in, "fuzz.json");
    std::ostringstream out;
    forcenet::io::write_diagrams(out, r, forcenet::io::parse_diagram_format("json"));
    std::istringstream back_in(out.str());
    const auto back = forcenet::io::read_diagram_json(back_in, "round-trip");
    check(back.diagrams.size() == r.diagrams.size(), "round trip: diagram count");
    for (std::size_t k = 0; k < r.diagrams.size(); ++k) {
      check(back.diagrams[k].pairs == r.diagrams[k].pairs, "round trip: pairs");
      check(back.diagrams[k].essential == r.diagrams[k].essential, "round trip: essential");
    }
  } catch (const forcenet::Error&) {
  }
  return 0;
}
