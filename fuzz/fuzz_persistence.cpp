// libFuzzer harness: the filtration + persistence path fed by parsed
// networks. The first byte picks the options (normalisation, rattlers,
// 3-cycles, dimension, max-hom); the rest is a contact file. Small networks
// (<= 80 contacts) go through both backends, which must agree exactly; every
// diagram must be well formed and the complex-size bound must hold.
#include <cmath>
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/resources.hpp"
#include "fuzz_support.hpp"

namespace ft = forcenet::topology;
using forcenet::fuzz::check;

namespace {

void check_well_formed(const std::vector<ft::Diagram>& ds) {
  for (const auto& d : ds) {
    for (const auto& p : d.pairs) {
      check(std::isfinite(p.birth) && std::isfinite(p.death), "diagram: non-finite value");
      check(p.birth > p.death && p.death >= 0, "diagram: pair not birth > death >= 0");
    }
    for (double b : d.essential) check(std::isfinite(b) && b > 0, "diagram: essential birth not positive");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned bits = data[0];
  ft::FiltrationOptions options;
  options.normalize = (bits & 1) ? ft::Normalization::None : ft::Normalization::Mean;
  options.rattlers = (bits & 2) ? ft::RattlerPolicy::Keep : ft::RattlerPolicy::Remove;
  options.three_cycles = (bits & 4) ? ft::ThreeCycles::Keep : ft::ThreeCycles::Fill;
  options.dim = (bits & 8) ? 3 : 2;
  options.max_hom = static_cast<int>((bits >> 4) & 3) % options.dim;  // 0 .. dim - 1
  std::istringstream in{std::string(forcenet::fuzz::as_text(data + 1, size - 1))};
  ft::ContactNetwork network;
  try {
    network = forcenet::io::read_contacts(in, "fuzz.contacts");
  } catch (const forcenet::Error&) {
    return 0;
  }
  if (network.contact_count() > 80) return 0;
  try {
    const auto graph = ft::build_filtration(network, options);
    for (const auto& e : graph.edges) check(e.value > 0 && std::isfinite(e.value), "filtration: edge value");
    const auto native = ft::make_backend("native")->compute(graph);
    std::size_t built = 0;
    const auto gudhi = ft::make_backend("gudhi")->compute(graph, &built);
    check(native.size() == gudhi.size(), "backends: diagram count");
    for (std::size_t k = 0; k < native.size(); ++k) {
      check(native[k].pairs == gudhi[k].pairs, "backends: finite pairs differ");
      check(native[k].essential == gudhi[k].essential, "backends: essential classes differ");
    }
    check_well_formed(native);
    check(ft::estimate_complex(graph, *ft::make_backend("gudhi")).simplices >= static_cast<double>(built), "estimate below the simplex count");
  } catch (const forcenet::Error&) {
  }
  return 0;
}
