// libFuzzer harness: the MercuryDPM .fstat reader, every snapshot.
#include "forcenet/error.hpp"
#include "forcenet/io/mercury.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = forcenet::fuzz::write_scratch("run.fstat", forcenet::fuzz::as_text(data, size));
  try {
    forcenet::io::FstatSource source(path);
    while (auto snapshot = source.next()) {
      const auto& net = snapshot->network;
      for (std::size_t c = 0; c < net.contact_count(); ++c)
        forcenet::fuzz::check(net.force(c) >= 0, "fstat: negative force accepted");
    }
  } catch (const forcenet::Error&) {
  }
  return 0;
}
