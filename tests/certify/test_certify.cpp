// The certify job's input checks (cheap; label `fast`).  The whole
// job on the default truck is in test_certify_slow.cpp: minutes under ASan, so label `slow`.
#include <gtest/gtest.h>

#include <string>

#include "certify_test_support.hpp"
#include "trailercert/certify.hpp"

namespace trailercert {
namespace {

using test::load;

TEST(Certify, BadOptionsAreInputErrors) {
  CertifyOptions o;
  o.decay_rate = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(certify(load("truck-dolly-trailer.yaml"), o), InputError);
  o = {};
  o.max_curvature = 0.5;  // beyond the equilibrium limit
  EXPECT_THROW(certify(load("truck-dolly-trailer.yaml"), o), InputError);
}

}  // namespace
}  // namespace trailercert
