// The thesis's LMI problems at scale: a 1,024-vertex box LDI, synthesized and then analysed.
// About 1.5 s in Release, about two minutes under ASan + UBSan, so it is its own executable,
// labelled `slow`.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "lmi_test_support.hpp"
#include "trailercert/lmi.hpp"

namespace trailercert::lmi {
namespace {

using Eigen::MatrixXd;
using test::min_of;
using test::print;

// A 4-state, 1-input box LDI: 10 entries of (A, B) each at ± a small perturbation of a
// stabilizable nominal system, all 2¹⁰ = 1,024 combinations.  (4.48) plus I ⪯ S ⪯ tI: 1,026
// blocks, 15 scalars (10 of S, 4 of Y, t).
TEST(Scale, BoxLdiWith1024Vertices) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> unif(-1.0, 1.0);
  MatrixXd A0(4, 4), B0(4, 1);
  A0 << 0, 1, 0, 0,   //
      0, 0, 1, 0,     //
      0, 0, 0, 1,     //
      -0.1, 0.3, -0.2, 0.4;
  B0 << 0, 0.1, 0, 1;
  std::vector<std::pair<int, int>> where;  // 8 entries of A, 2 of B (column 4 of [A B])
  while (where.size() < 8) {
    const std::pair<int, int> rc{static_cast<int>(rng() % 4), static_cast<int>(rng() % 4)};
    if (std::find(where.begin(), where.end(), rc) == where.end()) where.push_back(rc);
  }
  where.push_back({1, 4});
  where.push_back({3, 4});
  std::vector<double> delta;
  for (std::size_t k = 0; k < where.size(); ++k) delta.push_back(0.05 * (1.0 + unif(rng)));
  std::vector<Vertex> V;
  for (int corner = 0; corner < 1024; ++corner) {
    MatrixXd AB(4, 5);
    AB << A0, B0;
    for (std::size_t k = 0; k < where.size(); ++k)
      AB(where[k].first, where[k].second) += ((corner >> k) & 1) ? delta[k] : -delta[k];
    V.push_back({AB.leftCols(4), AB.rightCols(1)});
  }
  const Design d = min_condition_number(V, 0.05);
  print("1024-vertex box", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_EQ(d.vertex_margins.size(), 1024u);
  EXPECT_GT(min_of(d.vertex_margins), 0.0);
  EXPECT_GE(d.objective, 1.0);
  // The gain it found, analysed on its own: also feasible, with P ⪰ I this time.
  const Design a = analyze(V, d.K, 0.05);
  print("1024-vertex analyze", a);
  ASSERT_TRUE(a.feasible) << a.message;
  EXPECT_GT(min_of(a.vertex_margins), 0.0);
  // κ(P) = κ(S): the best conditioning over all gains is attained by this gain, so the fixed-K
  // problem finds the same optimum (up to the margins, stated in different scales).
  EXPECT_NEAR(a.objective, d.objective, 1e-3 * d.objective);
}

}  // namespace
}  // namespace trailercert::lmi
