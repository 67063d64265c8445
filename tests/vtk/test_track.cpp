// optimal_matching (the matching behind a distance) and `pd-tool track`
// (vineyards) on a synthetic run whose vines are known.
#include <cmath>
#include <random>

#include "forcenet/error.hpp"
#include "forcenet/topology/distance.hpp"
#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

namespace ft = forcenet::topology;

ft::Diagram random_diagram(std::mt19937_64& rng, std::size_t n, std::size_t essential) {
  std::uniform_real_distribution<double> u(0.0, 4.0);
  ft::Diagram d;
  d.dim = 1;
  for (std::size_t k = 0; k < n; ++k) {
    double a = u(rng), b = u(rng);
    if (a == b) b += 0.5;
    d.pairs.push_back({std::max(a, b), std::min(a, b)});
  }
  for (std::size_t k = 0; k < essential; ++k) d.essential.push_back(u(rng));
  d.canonicalize();
  return d;
}

// The cost of a matching, by the distance's own rules, from the points.
double matching_cost(const ft::Diagram& a, const ft::Diagram& b, const ft::DiagramMatching& m,
                     const ft::DistanceOptions& o) {
  auto point = [](const ft::Diagram& d, std::size_t i) {
    return i < d.pairs.size() ? d.pairs[i] : ft::PersistencePair{d.essential[i - d.pairs.size()], 0};
  };
  std::vector<double> costs;
  for (auto [i, j] : m.matched) {
    const auto p = point(a, i), q = point(b, j);
    costs.push_back(std::max(std::abs(p.birth - q.birth), std::abs(p.death - q.death)));
  }
  for (auto i : m.a_to_diagonal) costs.push_back(point(a, i).lifespan() / 2);
  for (auto j : m.b_to_diagonal) costs.push_back(point(b, j).lifespan() / 2);
  if (o.metric == ft::Metric::Bottleneck) return costs.empty() ? 0 : *std::max_element(costs.begin(), costs.end());
  double sum = 0;
  for (double c : costs) sum += std::pow(c, o.p);
  return std::pow(sum, 1 / o.p);
}

TEST(OptimalMatching, CostsWhatTheDistanceSaysForEveryMetricAndPolicy) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const auto a = random_diagram(rng, 5 + trial % 30, 2), b = random_diagram(rng, 3 + trial % 25, 2);
    for (auto metric : {ft::Metric::Wasserstein, ft::Metric::Bottleneck})
      for (auto policy : {ft::EssentialPolicy::Match, ft::EssentialPolicy::Cap}) {
        ft::DistanceOptions o;
        o.metric = metric;
        o.p = trial % 2 ? 2.0 : 1.0;
        o.essential = policy;
        const auto m = ft::optimal_matching(a, b, o);
        EXPECT_EQ(m.distance, ft::diagram_distance(a, b, o));
        EXPECT_NEAR(matching_cost(a, b, m, o), m.distance, 1e-9 * (1 + m.distance)) << trial;
        // Every point is matched once or sent to the diagonal.
        EXPECT_EQ(m.matched.size() + m.a_to_diagonal.size(), a.size());
        EXPECT_EQ(m.matched.size() + m.b_to_diagonal.size(), b.size());
      }
  }
}

TEST(OptimalMatching, EssentialClassesOfDifferentCountsAreRefusedUnderMatch) {
  ft::Diagram a, b;
  a.essential = {1.0};
  ft::DistanceOptions o;
  EXPECT_THROW(ft::optimal_matching(a, b, o), forcenet::InputError);
  o.essential = ft::EssentialPolicy::Cap;
  EXPECT_EQ(ft::optimal_matching(a, b, o).a_to_diagonal, std::vector<std::size_t>{0});
}

std::string format(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

// A square loop a-b-c-d with a diagonal a-c: in 2D with filled cliques the
// loop is born at its weakest side and dies when the diagonal arrives.
std::string loop(int first, double birth, double death) {
  std::string s;
  const int a = first, b = first + 1, c = first + 2, d = first + 3;
  auto line = [&](int i, int j, double f) { s += std::to_string(i) + " " + std::to_string(j) + " " + format(f) + "\n"; };
  line(a, b, birth + 1);
  line(b, c, birth + 2);
  line(c, d, birth);
  line(d, a, birth + 3);
  line(a, c, death);
  return s;
}

class Track : public PdToolTest {};

TEST_F(Track, SyntheticRunGivesItsKnownVines) {
  // Loop A drifts, loop B drifts the other way, loop C appears in the last snapshot only.
  const char* head = "# dim 2\n";
  write("run/s0.contacts", head + loop(1, 5.0, 1.0) + loop(11, 3.0, 2.0));
  write("run/s1.contacts", head + loop(1, 4.8, 1.2) + loop(11, 3.1, 2.1));
  write("run/s2.contacts", head + loop(1, 4.6, 1.4) + loop(11, 3.2, 2.0) + loop(21, 2.5, 0.5));
  const auto r = tool("track " + shell_quote(path("run")) + " --normalize none --rattlers keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "vine,snapshot,birth,death,essential\n"
            "0,0,5,1,0\n0,1,4.8,1.2,0\n0,2,4.6,1.4,0\n"
            "1,0,3,2,0\n1,1,3.1,2.1,0\n1,2,3.2,2,0\n"
            "2,2,2.5,0.5,0\n");
  // The bottleneck matching follows the same vines here.
  const auto b = tool("track " + shell_quote(path("run")) + " --normalize none --rattlers keep --metric bottleneck");
  EXPECT_EQ(b.out, r.out) << b.err;
  // Short points can be left out before matching.
  const auto m = tool("track " + shell_quote(path("run")) + " --normalize none --rattlers keep --min-persistence 1.5");
  EXPECT_EQ(m.out, "vine,snapshot,birth,death,essential\n0,0,5,1,0\n0,1,4.8,1.2,0\n0,2,4.6,1.4,0\n1,2,2.5,0.5,0\n")
      << m.err;
}

TEST_F(Track, AVineEndsWhenItsPointGoesToTheDiagonal) {
  const char* head = "# dim 2\n";
  write("run/s0.contacts", head + loop(1, 5.0, 1.0) + loop(11, 3.0, 2.9));
  write("run/s1.contacts", head + loop(1, 5.0, 1.0));
  write("run/s2.contacts", head + loop(1, 5.0, 1.0) + loop(11, 3.0, 2.9));
  const auto r = tool("track " + shell_quote(path("run")) + " --normalize none --rattlers keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "vine,snapshot,birth,death,essential\n0,0,5,1,0\n0,1,5,1,0\n0,2,5,1,0\n1,0,3,2.9,0\n2,2,3,2.9,0\n");
}

TEST_F(Track, BadOptionsAreOneLineRefusals) {
  write("run/s0.contacts", std::string("# dim 2\n") + loop(1, 5.0, 1.0));
  expect_one_line_error(tool("track " + shell_quote(path("run")) + " --metric wasserstein --p 0.5"), "--p");
  expect_one_line_error(tool("track " + shell_quote(path("run")) + " --metric bottleneck --p 3"),
                        "the bottleneck matching has none");
  expect_one_line_error(tool("track " + shell_quote(path("run")) + " --hom-dim 2"), "--hom-dim 2");
  expect_one_line_error(tool("track " + shell_quote(path("missing"))), "missing");
}

}  // namespace
}  // namespace forcenet::testing
