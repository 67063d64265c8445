// pd-tool vtk --features / --fth and pd-tool locate --hom-dim 2, end to end:
// every file is opened by VTK's own reader (check_vtk.py under python3-vtk9).
#include <nlohmann/json.hpp>

#include <map>
#include <set>

#include "check_vtk.hpp"
#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

const std::string kExamples = FORCENET_SOURCE_DIR "/examples/";

class PdToolVtk : public PdToolTest {
protected:
  static std::string check(const std::vector<std::string>& args) { return check_vtk(args); }
};

TEST_F(PdToolVtk, FeaturesAndThresholdIn2D) {
  const auto out = path("f.vtp");
  const auto v = tool("vtk " + shell_quote(kExamples + "packing2d-rho085.contacts") +
                      " --features 0:5,1:10 --fth 1.5 -o " + shell_quote(out));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(check({out, "point:radius", "point:feature_h0", "point:feature_h1", "cell:feature_h1", "cell:above_fth",
                   "cell:force_normalized", "field:feature_h1_birth", "field:feature_h1_point",
                   "range:point:feature_h1=-1,9", "range:cell:feature_h1=-1,9", "range:cell:above_fth=0,1",
                   "range:point:feature_h0=-1,4"}),
            "");
}

TEST_F(PdToolVtk, VoidTrianglesIn3D) {
  const auto out = path("v.vtp");
  const auto v = tool("vtk " + shell_quote(kExamples + "packing3d-rho064.contacts") + " --features 1:3,2:2 --max-simplex-dim 2 -o " +
                      shell_quote(out));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(check({out, "point:feature_h2", "cell:feature_h2", "cell:kind", "cell:feature_h1",
                   "range:cell:feature_h2=-1,1", "range:cell:kind=0,2"}),
            "");
}

TEST_F(PdToolVtk, BadFeatureSpecsAreOneLineRefusals) {
  const auto file = shell_quote(kExamples + "packing2d-rho085.contacts");
  for (const char* bad : {"1", "1:", "3:4", "1:0", "1:4,1:5", "x:1", "1:2;"})
    expect_one_line_error(tool("vtk " + file + " --features '" + std::string(bad) + "' -o " + shell_quote(path("x.vtp"))),
                          "--features");
  expect_one_line_error(tool("vtk " + file + " --features 2:1 -o " + shell_quote(path("x.vtp"))), "2D");
  expect_one_line_error(tool("vtk " + file + " --fth -1 -o " + shell_quote(path("x.vtp"))), "--fth");
  EXPECT_FALSE(std::filesystem::exists(path("x.vtp")));
}

TEST_F(PdToolVtk, LocateVoidsOfTheShipped3DPacking) {
  const auto r = tool("locate " + shell_quote(kExamples + "packing3d-rho064.contacts") + " --hom-dim 2 --top 3 --max-simplex-dim 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dim"], 2);
  ASSERT_EQ(j["points"].size(), 3u);
  for (const auto& p : j["points"]) {
    // A closed surface: each edge on an even number of its triangles, its particles those of the triangles.
    std::map<std::pair<long long, long long>, int> uses;
    std::set<long long> seen;
    for (const auto& t : p["triangles"]) {
      std::vector<long long> ids = t.get<std::vector<long long>>();
      ASSERT_EQ(ids.size(), 3u);
      seen.insert(ids.begin(), ids.end());
      ++uses[{ids[0], ids[1]}];
      ++uses[{ids[0], ids[2]}];
      ++uses[{ids[1], ids[2]}];
    }
    ASSERT_GE(p["triangles"].size(), 4u);
    for (const auto& [e, n] : uses) EXPECT_EQ(n % 2, 0);
    EXPECT_EQ(std::vector<long long>(seen.begin(), seen.end()), p["particles"].get<std::vector<long long>>());
  }
}

TEST_F(PdToolVtk, LocateVoidsOfAHandMadeOctahedron) {
  const auto file = write_arg("octa.contacts",
                              "# dim 3\n1 3 2.0\n1 4 2.1\n1 5 2.2\n1 6 2.3\n2 3 2.4\n2 4 2.5\n2 5 2.6\n2 6 2.7\n"
                              "3 5 2.8\n3 6 2.9\n4 5 3.0\n4 6 1.5\n");
  const auto r = tool("locate " + file + " --hom-dim 2 --point 0 --normalize none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"][0]["particles"], nlohmann::json::parse("[1,2,3,4,5,6]"));
  EXPECT_EQ(j["points"][0]["triangles"].size(), 8u);
  EXPECT_EQ(j["points"][0]["essential"], true);
  expect_one_line_error(tool("locate " + shell_quote(kExamples + "packing2d-rho085.contacts") + " --hom-dim 2 --top 1"),
                        "2D");
}

}  // namespace
}  // namespace forcenet::testing
