// Sources over files on disk and the factory that recognises them (snapshot_sources.hpp).
#include "forcenet/io/snapshot_sources.hpp"

#include <algorithm>
#include <fstream>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/input_file.hpp"
#include "text_fields.hpp"

namespace forcenet::io {

namespace fs = std::filesystem;
using topology::Snapshot;

bool natural_less(std::string_view a, std::string_view b) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && digit(a[ei])) ++ei;
      while (ej < b.size() && digit(b[ej])) ++ej;
      // Compare the numbers without leading zeros by length, then digit by digit.
      std::size_t si = i, sj = j;
      while (si + 1 < ei && a[si] == '0') ++si;
      while (sj + 1 < ej && b[sj] == '0') ++sj;
      if (ei - si != ej - sj) return ei - si < ej - sj;
      if (auto c = a.substr(si, ei - si).compare(b.substr(sj, ej - sj)); c != 0) return c < 0;
      if (ei - i != ej - j) return ei - i < ej - j;  // "007" after "7": fewer leading zeros first
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

namespace {

std::vector<fs::path> sorted_files(const fs::path& dir, bool (*keep)(const fs::path&)) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file() && keep(it->path())) files.push_back(it->path());
  if (ec) throw ParseError(dir.string(), 0, "cannot read directory: " + ec.message());
  std::sort(files.begin(), files.end(),
            [](const fs::path& x, const fs::path& y) { return natural_less(x.filename().string(), y.filename().string()); });
  return files;
}

bool is_contact_file(const fs::path& p) { return without_gz(p).extension() == ".contacts"; }
bool is_lammps_local(const fs::path& p) {
  return without_gz(p).extension() != ".atoms" && sniff_lammps_dump(p) == LammpsDumpKind::Local;
}

// `# step N`, `# time T`, `# rho R` (also `key: value`, `key = value`) in the
// comment lines before the first contact.
void read_metadata(const fs::path& path, Snapshot& s) {
  const auto stream = open_input_file(path);
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string_view> words;
  while (std::getline(*stream, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (line[first] != '#') break;
    std::string cleaned = line.substr(first + 1);
    std::replace(cleaned.begin(), cleaned.end(), ':', ' ');
    std::replace(cleaned.begin(), cleaned.end(), '=', ' ');
    detail::split_fields(cleaned, words);
    // compress-demo's header line, "# forcenet contacts: ... stage 3 rho 0.56 step 175494":
    // its trailing key-value pairs, where they parse, say the same.
    if (words.size() > 2 && words[0] == "forcenet") {
      for (std::size_t k = 2; k + 1 < words.size(); ++k) {
        std::int64_t v = 0;
        if (words[k] == "step" && detail::parse_non_negative(words[k + 1], v) == detail::IntStatus::Ok) s.step = v;
        const auto d = detail::parse_double(words[k + 1]);
        if ((words[k] == "rho" || words[k] == "time") && d && std::isfinite(*d)) (words[k] == "rho" ? s.packing_fraction : s.time) = *d;
      }
      continue;
    }
    if (words.size() != 2) continue;
    const auto key = words[0];
    if (key == "step") {
      std::int64_t v = 0;
      if (detail::parse_non_negative(words[1], v) != detail::IntStatus::Ok)
        throw ParseError(input_name(path), line_no, "step " + detail::quote(words[1]) + " is not a non-negative integer");
      s.step = v;
    } else if (key == "time" || key == "rho" || key == "packing_fraction") {
      const auto v = detail::parse_double(words[1]);
      if (!v || !std::isfinite(*v))
        throw ParseError(input_name(path), line_no, std::string(key) + " " + detail::quote(words[1]) + " is not a finite number");
      (key == "time" ? s.time : s.packing_fraction) = *v;
    }
  }
}

}  // namespace

Snapshot read_contact_snapshot(const fs::path& contacts, const std::optional<fs::path>& positions) {
  const std::string label = is_standard_input(contacts) ? input_name(contacts) : contacts.filename().string();
  Snapshot s{read_contact_file(contacts, positions), label, {}, {}, {}, {}, {}, {}};
  read_metadata(contacts, s);
  return s;
}

ContactDirectorySource::ContactDirectorySource(const fs::path& directory)
    : files_(sorted_files(directory, is_contact_file)) {
  if (files_.empty()) throw ParseError(directory.string(), 0, "no *.contacts file in this directory");
}

std::optional<Snapshot> ContactDirectorySource::next() {
  if (next_ >= files_.size()) return std::nullopt;
  const auto& f = files_[next_++];
  return read_contact_snapshot(f, companion_positions(f));
}

SourceKind detect_source_kind(const fs::path& path) {
  if (is_standard_input(path)) {
    const auto stream = open_input_file(path);
    switch (sniff_lammps_dump(*stream)) {
      case LammpsDumpKind::Local: return SourceKind::LammpsDump;
      case LammpsDumpKind::Atoms:
        throw ParseError(input_name(path), 0, "is a LAMMPS atom dump (ITEM: ATOMS); give the dump local file of the contacts");
      case LammpsDumpKind::NotADump: break;
    }
    return SourceKind::ContactFile;
  }
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw ParseError(path.string(), 0, "cannot open: No such file or directory");
  if (fs::is_directory(status)) {
    if (!sorted_files(path, is_contact_file).empty()) return SourceKind::ContactDirectory;
    if (!sorted_files(path, is_lammps_local).empty()) return SourceKind::LammpsDirectory;
    throw ParseError(path.string(), 0, "no *.contacts file and no LAMMPS dump local file in this directory");
  }
  if (without_gz(path).extension() == ".fstat") return SourceKind::Fstat;
  switch (sniff_lammps_dump(path)) {
    case LammpsDumpKind::Local: return SourceKind::LammpsDump;
    case LammpsDumpKind::Atoms:
      throw ParseError(path.string(), 0,
                       "is a LAMMPS atom dump (ITEM: ATOMS); give the dump local file of the contacts "
                       "(the atom dump goes with it, as FILE.atoms or --atoms)");
    case LammpsDumpKind::NotADump: break;
  }
  return SourceKind::ContactFile;
}

namespace {

class SingleSnapshotSource final : public topology::SnapshotSource {
public:
  SingleSnapshotSource(fs::path contacts, std::optional<fs::path> positions)
      : contacts_(std::move(contacts)), positions_(std::move(positions)) {}
  std::optional<Snapshot> next() override {
    if (done_) return std::nullopt;
    done_ = true;
    return read_contact_snapshot(contacts_, positions_);
  }

private:
  fs::path contacts_;
  std::optional<fs::path> positions_;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<topology::SnapshotSource> open_snapshot_source(const fs::path& path, const SourceOptions& options) {
  switch (detect_source_kind(path)) {
    case SourceKind::ContactDirectory: return std::make_unique<ContactDirectorySource>(path);
    case SourceKind::LammpsDirectory: {
      std::vector<LammpsInput> inputs;
      for (auto& f : sorted_files(path, is_lammps_local)) {
        auto atoms = companion_atoms(f);
        inputs.push_back({std::move(f), std::move(atoms)});
      }
      return std::make_unique<LammpsDumpSource>(std::move(inputs), options.lammps);
    }
    case SourceKind::LammpsDump: {
      auto atoms = options.atoms ? options.atoms : companion_atoms(path);
      return std::make_unique<LammpsDumpSource>(std::vector<LammpsInput>{{path, atoms}}, options.lammps);
    }
    case SourceKind::Fstat: return std::make_unique<FstatSource>(path, options.fstat);
    case SourceKind::ContactFile: break;
  }
  std::optional<fs::path> positions = options.positions;
  if (!positions && !options.no_positions) positions = companion_positions(path);
  return std::make_unique<SingleSnapshotSource>(path, positions);
}

}  // namespace forcenet::io
