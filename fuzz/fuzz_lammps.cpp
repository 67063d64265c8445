// libFuzzer harness: the LAMMPS dump local reader, with a dump custom atom
// file when the input holds the separator line "@@ATOMS@@" (local dump
// before it, atom dump after it). Every snapshot of the run is read.
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/lammps.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = forcenet::fuzz::as_text(data, size);
  constexpr std::string_view kSeparator = "\n@@ATOMS@@\n";
  const auto cut = text.find(kSeparator);
  const auto local = forcenet::fuzz::write_scratch("local", text.substr(0, cut));
  std::optional<std::filesystem::path> atoms;
  if (cut != std::string_view::npos) atoms = forcenet::fuzz::write_scratch("atoms", text.substr(cut + kSeparator.size()));
  try {
    forcenet::io::LammpsDumpSource source({{local, atoms}});
    while (auto snapshot = source.next()) {
      const auto& net = snapshot->network;
      for (std::size_t c = 0; c < net.contact_count(); ++c)
        forcenet::fuzz::check(net.force(c) >= 0, "lammps: negative force accepted");
    }
  } catch (const forcenet::Error&) {
  }
  return 0;
}
