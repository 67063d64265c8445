// libFuzzer harness: open_input_file, the one door every reader comes in by
// (input_file.hpp): plain files, gzip data whatever the name, standard input.
//
// The first byte is the plan; the rest is the payload.
//   bits 0-1  how the payload is stored: 0 as it is; 1 gzip-compressed here;
//             2 compressed, then cut at the offset in the next two bytes;
//             3 compressed, then one byte (offset in the next two bytes) XORed
//             with the third.
//   bits 2-3  zlib level (1, 3, 6, 9) for the compressed plans
//   bit 4     the payload is diagram JSON rather than a contact file
//   bits 5-7  all set: the stored bytes are also fed through standard input,
//             in a forked child (standard input is read once per process),
//             for one such input in 256
//
// What must hold: the stream gives back exactly the payload when it was stored
// plain (without gzip's magic) or compressed whole; a cut stream is a
// ParseError; any other outcome is bytes or a ParseError. And a reader given
// the file by path answers exactly as the same reader given the payload as a
// stream under the same name: the same network, or the same one-line error.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "forcenet/io/input_file.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fio = forcenet::io;
using forcenet::fuzz::check;

std::string gzip(std::string_view text, int level) {
  z_stream z{};
  check(deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) == Z_OK, "deflateInit2");
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  check(deflate(&z, Z_FINISH) == Z_STREAM_END, "deflate");
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

bool has_magic(std::string_view s) {
  return s.size() >= 2 && static_cast<unsigned char>(s[0]) == 0x1f && static_cast<unsigned char>(s[1]) == 0x8b;
}

// Everything the stream gives, or nothing and the error.
struct Outcome {
  bool ok = false;
  std::string text;
};
Outcome read_all(const std::filesystem::path& path) {
  Outcome o;
  try {
    const auto in = fio::open_input_file(path);
    // Not `out << in->rdbuf()`, which would swallow the ParseError a bad gzip
    // stream throws and keep what came before it.
    o.text.assign(std::istreambuf_iterator<char>(*in), std::istreambuf_iterator<char>());
    o.ok = true;
  } catch (const forcenet::ParseError& e) {
    o.text = e.what();
    check(o.text.find('\n') == std::string::npos, "input_file: error message has several lines");
  }
  return o;
}

// A network (or diagrams) in a canonical text, or "error: " and the message.
std::string contacts_answer(const std::function<forcenet::topology::ContactNetwork()>& read) {
  try {
    const auto net = read();
    std::ostringstream out;
    fio::write_contacts(out, net);
    if (net.has_geometry()) fio::write_positions(out, net);
    return out.str();
  } catch (const forcenet::Error& e) {
    return std::string("error: ") + e.what();
  }
}
std::string json_answer(const std::function<forcenet::topology::PersistenceResult()>& read) {
  try {
    const auto r = read();
    std::ostringstream out;
    for (const auto& d : r.diagrams) {
      out << d.dim << ':';
      for (const auto& p : d.pairs) out << ' ' << p.birth << ',' << p.death;
      for (double b : d.essential) out << ' ' << b;
      out << '\n';
    }
    return out.str();
  } catch (const forcenet::Error& e) {
    return std::string("error: ") + e.what();
  }
}

// Standard input in a child process: the bytes come back as the file gave
// them, and a second open (the kept copy) gives them again.
void through_standard_input(const std::filesystem::path& stored, const Outcome& expected) {
  const pid_t pid = ::fork();
  check(pid >= 0, "fork");
  if (pid == 0) {
    const int fd = ::open(stored.c_str(), O_RDONLY);
    if (fd < 0 || ::dup2(fd, STDIN_FILENO) < 0) ::_exit(3);
    const auto first = read_all("-");
    const auto second = read_all("-");
    // A failed read of standard input is reported as <stdin>, so only the
    // verdict and the bytes are compared.
    if (first.ok != expected.ok || (first.ok && first.text != expected.text)) ::_exit(4);
    // After a failed first read nothing is kept, and a second open reads on
    // from where the first stopped (io/src/input_file.cpp); programs stop at
    // the first error, so only a kept copy is compared.
    if (first.ok && (!second.ok || second.text != first.text)) ::_exit(5);
    ::_exit(0);
  }
  int status = 0;
  pid_t got = -1;
  do got = ::waitpid(pid, &status, 0);  // libFuzzer's timer (-timeout) interrupts it every second
  while (got < 0 && errno == EINTR);
  check(got == pid, "waitpid");
  if (WIFSIGNALED(status)) forcenet::fuzz::finding("standard input: the reading child died on a signal");
  check(WEXITSTATUS(status) != 3, "standard input: the child could not redirect its input");
  check(WEXITSTATUS(status) != 4, "standard input: gives other bytes than the file");
  check(WEXITSTATUS(status) != 5, "standard input: a second open gives other bytes than the first");
  // Anything else is a sanitizer report (ASan exits 1), printed by the child.
  check(WEXITSTATUS(status) == 0, "standard input: the reading child failed");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned plan = data[0];
  std::string_view rest = forcenet::fuzz::as_text(data + 1, size - 1);
  const unsigned storage = plan & 3u;
  constexpr std::array<int, 4> kLevels = {1, 3, 6, 9};
  const int level = kLevels[(plan >> 2) & 3u];
  std::size_t offset = 0;
  unsigned mask = 0;
  if (storage >= 2) {
    if (rest.size() < 3) return 0;
    offset = static_cast<unsigned char>(rest[0]) | (static_cast<std::size_t>(static_cast<unsigned char>(rest[1])) << 8);
    mask = static_cast<unsigned char>(rest[2]);
    rest.remove_prefix(3);
  }
  const std::string payload(rest);
  std::string stored = storage == 0 ? payload : gzip(payload, level);
  bool cut = false;
  if (storage == 2) {
    offset %= stored.size();  // strictly shorter than the whole stream
    stored.resize(offset);
    cut = offset >= 2;  // below two bytes there is no magic: plain bytes
  } else if (storage == 3) {
    offset %= stored.size();
    stored[offset] = static_cast<char>(stored[offset] ^ (mask | 1u));
  }
  const auto path = forcenet::fuzz::write_scratch("input", stored);

  const Outcome got = read_all(path);
  if (storage == 0 && !has_magic(payload)) {
    check(got.ok && got.text == payload, "input_file: a plain file does not read back as itself");
  } else if (storage == 1) {
    check(got.ok && got.text == payload, "input_file: gzip data does not decompress to what was compressed");
  } else if (storage == 2 && !cut) {
    check(got.ok && got.text == stored, "input_file: a stub of a gzip stream is not read as plain bytes");
  } else if (cut) {
    check(!got.ok, "input_file: a cut gzip stream was read without an error");
  }
  if (!got.ok) check(got.text.find(path.string()) != std::string::npos, "input_file: error does not name the file");

  // The readers by path against the same readers on the bytes the stream gave.
  if (got.ok) {
    const std::string name = path.string();
    if (plan & 0x10u) {
      const auto by_path = json_answer([&] { return fio::read_diagram_json(path); });
      const auto by_stream = json_answer([&] {
        std::istringstream in(got.text);
        return fio::read_diagram_json(in, name);
      });
      check(by_path == by_stream, "diagram JSON: by path (through input_file) differs from the same bytes as a stream");
    } else {
      const auto by_path = contacts_answer([&] { return fio::read_contact_file(path); });
      const auto by_stream = contacts_answer([&] {
        std::istringstream in(got.text);
        return fio::read_contacts(in, name);
      });
      check(by_path == by_stream, "contacts: by path (through input_file) differs from the same bytes as a stream");
    }
  }

  // A fork of this process costs tens of ms (its sanitizer shadow), so only
  // one standard-input plan in 256, picked by a hash of the whole input (the
  // same input always makes the same choice, so findings reproduce).
  if ((plan >> 5) == 7u && std::hash<std::string_view>{}(forcenet::fuzz::as_text(data, size)) % 256 == 0)
    through_standard_input(path, got);
  return 0;
}
