// SDPLIB accuracy: every problem of ../shared/data/sdplib agrees with optimal.tsv to the digits
// the table gives, with all six DIMACS errors (CSDP's normalization) within the bound; infp1 and
// infd1 end infeasible with certificates checked here from the data.  Skipped when absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sdp_test_support.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::sdp {
namespace {

struct Row {
  std::string name;
  std::string optimum;  // as printed in the table (SDPA convention), or "primal"/"dual" infeasible
};

std::vector<Row> table() {
  std::vector<Row> rows;
  std::ifstream in(std::string(TRAILERCERT_SDPLIB_DIR) + "/optimal.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string name, m, n, optimum;
    if (std::getline(s, name, '\t') && std::getline(s, m, '\t') && std::getline(s, n, '\t') &&
        std::getline(s, optimum, '\t'))
      rows.push_back({name, optimum});
  }
  if (rows.empty()) rows.push_back({"absent", ""});
  return rows;
}

// Problems whose DIMACS errors our solver does not yet bring to 1e-7: the bound it reaches now
// (a regression guard, not the goal; docs/benchmarks/sdp.md lists them).  The hinf problems
// have no interior: where their runs end moves by an order of magnitude with rounding-level
// changes anywhere in the solver (hinf1 and hinf9 reached 1e-8 in some builds, 1e-5 in others),
// so their bounds leave that much room.  hinf9 meets 1e-7 since the early end game
// (docs/sdp.md, "End game": 2.3e-9 and 2.5e-9 in the variants tried); its bound, 1e-6, is
// loose for builds whose rounding differs but catches a fall back to 5e-5.  hinf2 and hinf3
// reach 5.6e-7 and 6.7e-7 since a failed end game is abandoned (8.0e-6 and 2.6e-6 before); their
// bounds stay, for the same reason.  Since the extended-precision retry (Settings::precision,
// docs/sdp.md) hinf2, hinf3 and hinf8 meet 1e-7 (3.9e-9, 2.6e-8, 1.8e-8) and are held to it;
// hinf1 (7.7e-9 now), hinf4 (6.4e-8), hinf5 (2.0e-7), hinf6 (8.6e-8) and hinf7 (1.5e-6, its
// double result) keep room for rounding.
const std::map<std::string, double>& shortfalls() {
  static const std::map<std::string, double> m = {
      {"hinf1", 5e-6}, {"hinf4", 5e-7}, {"hinf5", 2e-6}, {"hinf6", 5e-5},
      {"hinf7", 2e-5}, {"hinf9", 1e-6}};
  return m;
}

// One unit in the last digit the table prints: "2.0326e+00" → 1e-4.
double last_digit_unit(const std::string& printed) {
  const auto e = printed.find_first_of("eE");
  const std::string mantissa = printed.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::stoi(printed.substr(e + 1));
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

void PrintTo(const Row& r, std::ostream* os) { *os << r.name; }

class Sdplib : public ::testing::TestWithParam<Row> {};

TEST_P(Sdplib, MatchesTheTable) {
  const Row& row = GetParam();
  const std::string path = std::string(TRAILERCERT_SDPLIB_DIR) + "/" + row.name + ".dat-s";
  if (row.name == "absent" || !std::filesystem::exists(path))
    GTEST_SKIP() << "SDPLIB not found in " << TRAILERCERT_SDPLIB_DIR << " (optional data)";
  const Problem p = read_sdpa(path);
  const Result r = solve(p);
  const Info& info = r.info;
  if (row.optimum.find("infeasible") != std::string::npos) {
    if (row.optimum.rfind("primal", 0) == 0) {
      // No x makes the LMI hold: Y ⪰ 0 with ⟨F₀,Y⟩ = 1 and ⟨Fᵢ,Y⟩ ≈ 0.
      ASSERT_EQ(info.status, Status::primal_infeasible) << info.FullReport();
      const auto& Y = r.solution.primal_infeasibility_certificate;
      const Eigen::VectorXd ip = testing::inner_products(p, Y);
      EXPECT_NEAR(ip[0], 1.0, 1e-9);
      EXPECT_LE(ip.tail(p.num_variables).norm(), 1e-7);
      EXPECT_GE(testing::min_eigenvalue(Y), -1e-12 * testing::max_abs(Y));
    } else {
      // The primal is unbounded: cᵀx = −1 with Σ xᵢFᵢ ⪰ 0.
      ASSERT_EQ(info.status, Status::dual_infeasible) << info.FullReport();
      const Eigen::VectorXd& x = r.solution.dual_infeasibility_certificate;
      EXPECT_NEAR(p.c.dot(x), -1.0, 1e-9);
      const auto S = testing::combine(p, [&](int i) { return i == 0 ? 0.0 : x[i - 1]; });
      EXPECT_GE(testing::min_eigenvalue(S), -1e-7 * (1 + testing::max_abs(S)));
    }
    return;
  }
  const double optimum = std::stod(row.optimum);
  const double unit = last_digit_unit(row.optimum);
  EXPECT_NEAR(info.primal_objective, optimum, unit) << info.FullReport();
  EXPECT_NEAR(info.dual_objective, optimum, unit) << info.FullReport();
  double bound = 1e-7;
  if (auto it = shortfalls().find(row.name); it != shortfalls().end()) bound = it->second;
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::fabs(info.dimacs[i]), bound) << "DIMACS error " << i + 1 << "\n" << info.FullReport();
}

INSTANTIATE_TEST_SUITE_P(Table, Sdplib, ::testing::ValuesIn(table()),
                         testing::NameOf{});

TEST(ProjectLmi, TruckDollyTrailerBackwardBox) {
  const std::string path = std::string(TRAILERCERT_LMI_DIR) + "/tdt-backward-box-1024.dat-s";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found (optional data)";
  const Result r = solve(read_sdpa(path));
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, -1.29818e-01, 1e-6);  // CSDP 6.2 and SDPA 7.3 agree
}

}  // namespace
}  // namespace trailercert::sdp
