// gen_contact_network: writes a large synthetic 2D contact network in the plain
// contact format (docs/formats.md), for the resource tests of pd-tool
// (docs/reliability.md, "A 10^7-contact network"). Particles sit on a
// triangular lattice (a sheared square grid with one diagonal), each lattice
// bond is a contact with probability 1 - drop, and forces are exponential with
// mean 1 (the usual tail of granular force distributions). Same arguments,
// same bytes.
//
//   gen_contact_network CONTACTS [SEED] [DROP] > net.contacts
//
// Exit codes: 0 success, 2 bad arguments, 1 write failure.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

namespace {

std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
double uniform(std::uint64_t& state) { return static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53; }

bool parse(const char* text, double& value) {
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: gen_contact_network CONTACTS [SEED] [DROP] > net.contacts\n");
    return 2;
  }
  double count_d = 0, seed_d = 1, drop = 0.1;
  if (!parse(argv[1], count_d) || count_d < 1 || count_d > 1e10 || count_d != std::floor(count_d)) {
    std::fprintf(stderr, "gen_contact_network: CONTACTS must be a whole number in [1, 1e10], got '%s'\n", argv[1]);
    return 2;
  }
  if (argc > 2 && (!parse(argv[2], seed_d) || seed_d < 0 || seed_d != std::floor(seed_d))) {
    std::fprintf(stderr, "gen_contact_network: SEED must be a whole number >= 0, got '%s'\n", argv[2]);
    return 2;
  }
  if (argc > 3 && (!parse(argv[3], drop) || !(drop >= 0) || !(drop < 1))) {
    std::fprintf(stderr, "gen_contact_network: DROP must lie in [0, 1), got '%s'\n", argv[3]);
    return 2;
  }
  const auto target = static_cast<std::uint64_t>(count_d);
  std::uint64_t state = static_cast<std::uint64_t>(seed_d);
  // Three bonds per site; a square grid of side W with ~target / (3 (1 - drop)) sites.
  const auto side = static_cast<std::uint64_t>(std::ceil(std::sqrt(static_cast<double>(target) / (3.0 * (1.0 - drop))))) + 2;
  std::printf("# forcenet contacts: synthetic triangular lattice %llu x %llu, bond kept with probability %.3g, "
              "exponential forces (mean 1), seed %llu\n# dim 2\n# columns: i j force\n",
              static_cast<unsigned long long>(side), static_cast<unsigned long long>(side), 1.0 - drop,
              static_cast<unsigned long long>(seed_d));
  static char buf[1 << 16];
  std::size_t used = 0;
  std::uint64_t written = 0;
  auto flush = [&] {
    if (used && std::fwrite(buf, 1, used, stdout) != used) {
      std::fprintf(stderr, "gen_contact_network: write failed\n");
      std::exit(1);
    }
    used = 0;
  };
  auto put = [&](std::uint64_t i, std::uint64_t j, double f) {
    if (used + 96 > sizeof buf) flush();
    char* p = buf + used;
    char* const end = buf + sizeof buf - 3;  // room for the two separators and the newline
    auto field = [&](auto value) {
      const auto r = std::to_chars(p, end, value);
      if (r.ec != std::errc()) std::abort();  // 96 bytes always suffice
      p = r.ptr;
    };
    field(i);
    *p++ = ' ';
    field(j);
    *p++ = ' ';
    const auto r = std::to_chars(p, end, f, std::chars_format::general, 9);
    if (r.ec != std::errc()) std::abort();
    p = r.ptr;
    *p++ = '\n';
    used = static_cast<std::size_t>(p - buf);
  };
  for (std::uint64_t y = 0; y < side && written < target; ++y)
    for (std::uint64_t x = 0; x < side && written < target; ++x) {
      const std::uint64_t i = y * side + x;
      const std::uint64_t neighbours[3] = {x + 1 < side ? i + 1 : i, y + 1 < side ? i + side : i,
                                           x + 1 < side && y + 1 < side ? i + side + 1 : i};
      for (std::uint64_t j : neighbours) {
        if (j == i || written == target) continue;
        if (uniform(state) < drop) continue;
        put(i, j, -std::log1p(-uniform(state)) + 1e-9);
        ++written;
      }
    }
  flush();
  if (std::fflush(stdout) != 0 || written != target) {
    std::fprintf(stderr, "gen_contact_network: wrote %llu of %llu contacts\n", static_cast<unsigned long long>(written),
                 static_cast<unsigned long long>(target));
    return 1;
  }
  return 0;
}
