// Diagram writers: the JSON schema of docs/formats.md, CSV and GUDHI text.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/diagram_file.hpp"

namespace forcenet::io {
namespace {

topology::PersistenceResult example() {
  topology::PersistenceResult r;
  r.dim = 2;
  r.max_hom = 1;
  r.backend = "gudhi";
  r.mean_force = 0.1 + 0.2;
  r.particles = 4;
  r.contacts = 5;
  r.diagrams.resize(2);
  r.diagrams[0].dim = 0;
  r.diagrams[0].pairs = {{3.0, 1.0 / 3.0}};
  r.diagrams[0].essential = {5.0};
  r.diagrams[1].dim = 1;
  r.diagrams[1].essential = {0.1};
  return r;
}

TEST(DiagramFile, JsonFollowsTheSchemaAndRoundTripsDoubles) {
  std::ostringstream out;
  write_diagrams(out, example(), DiagramFormat::Json);
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["format"], "forcenet-diagrams");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["normalization"], "mean");
  EXPECT_EQ(j["mean_force"].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(j["particles"], 4);
  EXPECT_EQ(j["contacts"], 5);
  ASSERT_EQ(j["diagrams"].size(), 2u);
  EXPECT_EQ(j["diagrams"][0]["dim"], 0);
  EXPECT_EQ(j["diagrams"][0]["pairs"][0][1].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["diagrams"][0]["essential"][0].get<double>(), 5.0);
  EXPECT_TRUE(j["diagrams"][1]["pairs"].empty());
}

TEST(DiagramFile, CsvAndGudhiText) {
  std::ostringstream csv, gudhi;
  write_diagrams(csv, example(), DiagramFormat::Csv);
  write_diagrams(gudhi, example(), DiagramFormat::Gudhi);
  EXPECT_EQ(csv.str(), "dim,birth,death\n0,3,0.3333333333333333\n0,5,inf\n1,0.1,inf\n");
  EXPECT_EQ(gudhi.str(), "0 3 0.3333333333333333\n0 5 inf\n1 0.1 inf\n");
}

TEST(DiagramFile, FormatNames) {
  EXPECT_EQ(parse_diagram_format("csv"), DiagramFormat::Csv);
  EXPECT_THROW(parse_diagram_format("xml"), InputError);
}

}  // namespace
}  // namespace forcenet::io
