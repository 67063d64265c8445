// Every reader opens its input through open_input_file: gzip data is read
// as it is (by its magic bytes), "-" is standard input, bad gzip is one
// clear ParseError, and a contact file with a header but no contact is an
// empty network while a file with nothing in it stays an error.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/io/lammps.hpp"
#include "forcenet/io/snapshot_sources.hpp"
#include "run_command.hpp"

namespace forcenet::io {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = testing::scratch_dir(std::string("input-file-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path plain(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path gzipped(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    gzFile f = gzopen(p.c_str(), "wb");
    EXPECT_NE(f, nullptr);
    EXPECT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
    gzclose(f);
    return p;
  }
  static std::string bytes(const fs::path& p) { return testing::read_text(p); }

  fs::path dir_;
};

const std::string kNet = "# forcenet contacts\n# dim 2\n1 2 1.5\n2 3 0.5\n3 1 2\n1 y- 1\n";

std::string all_of(std::istream& in) {
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(InputFile, GzipIsReadByItsMagicBytesWhateverTheName) {
  const auto gz = gzipped("net.contacts.gz", kNet);
  const auto odd = gzipped("net.contacts", kNet);  // gzip without the .gz suffix
  EXPECT_EQ(all_of(*open_input_file(gz)), kNet);
  EXPECT_EQ(all_of(*open_input_file(odd)), kNet);
  const auto a = read_contact_file(plain("plain.contacts", kNet));
  const auto b = read_contact_file(gz);
  ASSERT_EQ(b.contact_count(), a.contact_count());
  EXPECT_EQ(b.wall_contact_count(), 1u);
  EXPECT_EQ(b.dim(), 2);
  EXPECT_EQ(b.force(2), a.force(2));
}

TEST_F(InputFile, CompanionsFollowTheNameWithoutGz) {
  const auto contacts = gzipped("p.contacts.gz", kNet);
  const auto positions = gzipped("p.positions.gz", "1 0 0 0.5\n2 1 0 0.5\n3 0.5 0.8 0.5\n");
  EXPECT_EQ(companion_positions(contacts), positions);
  plain("p.positions", "1 0 0 0.5\n2 1 0 0.5\n3 0.5 0.8 0.5\n");
  EXPECT_EQ(companion_positions(contacts), dir_ / "p.positions");  // the plain one first
  EXPECT_EQ(without_gz(contacts), dir_ / "p.contacts");
  EXPECT_EQ(companion_positions("-"), std::nullopt);
  const auto net = read_contact_file(contacts, companion_positions(contacts));
  EXPECT_TRUE(net.has_geometry());
}

TEST_F(InputFile, GzippedSourcesAreRecognised) {
  gzipped("run.fstat.gz", "");
  EXPECT_EQ(detect_source_kind(dir_ / "run.fstat.gz"), SourceKind::Fstat);
  const std::string dump =
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ENTRIES c_p[1] c_p[2] c_f\n1 2 0.5\n";
  gzipped("c.local.gz", dump);
  EXPECT_EQ(detect_source_kind(dir_ / "c.local.gz"), SourceKind::LammpsDump);
  EXPECT_EQ(sniff_lammps_dump(dir_ / "c.local.gz"), LammpsDumpKind::Local);
  fs::create_directories(dir_ / "run");
  gzipped("run/s1.contacts.gz", kNet);
  plain("run/s2.contacts", kNet);
  ContactDirectorySource source(dir_ / "run");
  EXPECT_EQ(source.size(), 2u);
  EXPECT_EQ(source.next()->label, "s1.contacts.gz");
}

TEST_F(InputFile, CorruptGzipIsOneClearError) {
  std::string packed;
  {
    const auto p = gzipped("good.gz", kNet + kNet + kNet);
    packed = bytes(p);
  }
  // A flipped byte in the deflate data, and a stream cut in half.
  std::string flipped = packed;
  flipped[14] = static_cast<char>(flipped[14] ^ 0x5a);
  const auto bad = plain("bad.contacts", flipped);
  const auto cut = plain("cut.contacts", packed.substr(0, packed.size() / 2));
  for (const auto& [path, fragment] : {std::pair{bad, std::string("gzip")}, std::pair{cut, std::string("truncated gzip")}}) {
    try {
      (void)read_contact_file(path);
      ADD_FAILURE() << path << " was read";
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  // The other readers say the same.
  EXPECT_THROW((void)read_diagram_json(cut), ParseError);
}

TEST_F(InputFile, StandardInputCanBeLookedAtThenRead) {
  // Standard input is read once per process and kept: this test owns that
  // one read (gzip on standard input is tested end to end, in test_pd_tool).
  const auto file = plain("net.contacts", kNet);
  const int saved = ::dup(STDIN_FILENO);
  std::FILE* f = std::fopen(file.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  ::dup2(::fileno(f), STDIN_FILENO);
  EXPECT_EQ(detect_source_kind("-"), SourceKind::ContactFile);  // looks at it...
  const auto net = read_contact_file("-");                       // ...then reads it
  EXPECT_EQ(net.contact_count(), 3u);
  EXPECT_EQ(all_of(*open_input_file("-")), kNet);
  EXPECT_EQ(input_name("-"), "<stdin>");
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
  std::fclose(f);
}

TEST_F(InputFile, HeaderWithoutContactsIsAnEmptyNetwork) {
  const auto net = read_contact_file(plain("dilute.contacts", "# forcenet contacts: stage 3\n# dim 3\n"));
  EXPECT_EQ(net.contact_count(), 0u);
  EXPECT_EQ(net.dim(), 3);
  const auto with_positions =
      read_contact_file(plain("d.contacts", "# only a comment\n"), plain("d.positions", "1 0 0 1\n2 3 0 1\n"));
  EXPECT_EQ(with_positions.particle_count(), 2u);
  EXPECT_EQ(with_positions.contact_count(), 0u);
  for (const auto* text : {"", "# just a comment\n\n"}) {
    try {
      (void)read_contact_file(plain("empty.contacts", text));
      ADD_FAILURE() << "read '" << text << "'";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("no contacts and no '# forcenet contacts' header"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace forcenet::io
