// The proved LDI: it encloses sampled Jacobians, its bounds are tight (1 % less and the proof
// fails), and the thesis's bicycle example (4.46)-(4.47) comes out.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "trailercert/ldi.hpp"
#include "trailercert/models.hpp"

namespace trailercert {
namespace {

VehicleGeometry default_truck() {
  return load_vehicle(std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml");
}

ParameterSet default_set(int direction) {
  return ParameterSet{direction, 0.09, {0.02, 0.02}, {0.0, 0.0}};
}

class DefaultTruckLdi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vehicle_ = new VehicleGeometry(default_truck());
    ldi_ = new ldi::ProvedLdi(ldi::build_ldi(*vehicle_, default_set(-1)));
    std::cout << ldi_->Report();
  }
  static void TearDownTestSuite() {
    delete ldi_;
    delete vehicle_;
  }
  static VehicleGeometry* vehicle_;
  static ldi::ProvedLdi* ldi_;
};
VehicleGeometry* DefaultTruckLdi::vehicle_ = nullptr;
ldi::ProvedLdi* DefaultTruckLdi::ldi_ = nullptr;

TEST_F(DefaultTruckLdi, EnclosesRandomSamplesOfTheParameterSet) {
  const ParameterSet& set = ldi_->set;
  const std::vector<double> lo = set.lower(), hi = set.upper();
  std::mt19937 rng(2024);
  for (int k = 0; k < 100000; ++k) {
    std::vector<double> p(lo.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    const std::vector<double> e = error_jacobian_entries(*vehicle_, set.direction, nominal_at(*vehicle_, p));
    for (const ldi::EntryBound& b : ldi_->entries) {
      ASSERT_GE(e[b.index], b.lo) << b.name << " sample " << k;
      ASSERT_LE(e[b.index], b.hi) << b.name << " sample " << k;
    }
  }
}

TEST_F(DefaultTruckLdi, VerticesAreTheCornersOfTheProvedBox) {
  const std::vector<std::size_t> varying = ldi_->varying();
  EXPECT_GE(varying.size(), 8U);
  ASSERT_EQ(ldi_->vertices.size(), std::size_t{1} << varying.size());
  const std::size_t nx = ldi_->num_states;
  for (const ldi::Vertex& v : ldi_->vertices) {
    for (const ldi::EntryBound& b : ldi_->entries) {
      const double x = b.index < nx * nx ? v.A(static_cast<Eigen::Index>(b.index / nx), static_cast<Eigen::Index>(b.index % nx))
                                         : v.B(static_cast<Eigen::Index>(b.index - nx * nx), 0);
      if (b.varying) {
        EXPECT_TRUE(x == b.lo || x == b.hi) << b.name;
      } else {
        EXPECT_GE(x, b.lo);
        EXPECT_LE(x, b.hi);
      }
    }
  }
  // The proof's leaves lie in the parameter box.
  const std::vector<double> lo = ldi_->set.lower(), hi = ldi_->set.upper();
  for (const ldi::Box& box : ldi_->proof.leaves) {
    for (std::size_t i = 0; i < lo.size(); ++i) {
      EXPECT_GE(box.lo[i], lo[i]);
      EXPECT_LE(box.hi[i], hi[i]);
    }
  }
}

TEST_F(DefaultTruckLdi, ShrinkingAnyProvedBoundByOnePercentFailsTheProof) {
  std::vector<double> lower, upper;
  for (const ldi::EntryBound& b : ldi_->entries) {
    lower.push_back(b.lo);
    upper.push_back(b.hi);
  }
  std::vector<std::vector<double>> probes;
  for (const ldi::EntryBound& b : ldi_->entries) {
    if (!b.attained()) continue;
    probes.push_back(b.argmin);
    probes.push_back(b.argmax);
  }
  int checked = 0;
  for (const ldi::EntryBound& b : ldi_->entries) {
    if (!b.attained()) continue;  // a cancellation: its bound is interval arithmetic's, not attained
    ++checked;
    const double shrink = 0.01 * (b.hi - b.lo);
    for (int side = 0; side < 2; ++side) {
      std::vector<double> lo = lower, hi = upper;
      (side == 0 ? lo[b.index] : hi[b.index]) += side == 0 ? shrink : -shrink;
      const ldi::Proof proof = ldi::prove_entry_bounds(*vehicle_, ldi_->set, lo, hi, ldi::Options{}, probes);
      EXPECT_EQ(proof.status, ldi::ProofStatus::counterexample) << b.name << (side == 0 ? " lower" : " upper");
      EXPECT_EQ(proof.failing_entry, b.index);
    }
  }
  EXPECT_GE(checked, 8);
  // And the unshrunk bounds are proved, probes included.
  EXPECT_EQ(ldi::prove_entry_bounds(*vehicle_, ldi_->set, lower, upper, ldi::Options{}, probes).status,
            ldi::ProofStatus::proved);
}

// Example 4.3.3: the bicycle on paths with |kappa0| <= 0.3 has A = [0 1; -kappa0^2 0], B = [0; 1],
// so only A[1][0] varies, over [-0.09, 0]: the vertices (4.47).
TEST(Ldi, BicycleExampleGivesTheThesisVertices) {
  const VehicleGeometry bike = load_vehicle(std::string(TRAILERCERT_VEHICLES_DIR) + "/bicycle.yaml");
  ParameterSet set{1, 0.3, {}, {}};
  const ldi::ProvedLdi ldi = ldi::build_ldi(bike, set);
  ASSERT_EQ(ldi.varying().size(), 1U);
  const ldi::EntryBound& b = ldi.entries[ldi.varying()[0]];
  EXPECT_EQ(b.name, "A[1][0]");
  EXPECT_NEAR(b.lo, -0.09, 1e-5);  // the proof's slack: 1e-4 of the range
  EXPECT_NEAR(b.hi, 0.0, 1e-5);
  EXPECT_LE(b.lo, -0.09);
  EXPECT_GE(b.hi, 0.0);
  ASSERT_EQ(ldi.vertices.size(), 2U);
  EXPECT_NEAR(ldi.vertices[0].A(0, 1), 1.0, 1e-15);
  EXPECT_NEAR(ldi.vertices[0].B(1, 0), 1.0, 1e-15);
}

TEST(Ldi, OptionsAreValidated) {
  ldi::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.relative_slack = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("relative_slack"), std::string::npos);
}

}  // namespace
}  // namespace trailercert
