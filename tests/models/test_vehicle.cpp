#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace trailercert {
namespace {

const std::string kDir = TRAILERCERT_VEHICLES_DIR;

TEST(Vehicle, ShippedVehiclesLoad) {
  const VehicleGeometry truck = test::default_truck();
  EXPECT_EQ(truck.num_trailers(), 2u);
  EXPECT_DOUBLE_EQ(truck.length(1), 4.6);
  EXPECT_DOUBLE_EQ(truck.hitch_offset(1), 1.7);
  EXPECT_DOUBLE_EQ(truck.length(2), 3.9);
  EXPECT_DOUBLE_EQ(truck.length(3), 8.0);
  EXPECT_DOUBLE_EQ(truck.hitch_offset(2), 0.0);
  EXPECT_NEAR(truck.truck.max_steering_angle, M_PI / 4, 1e-4);
  EXPECT_EQ(truck.trailers[0].name, "dolly");

  const VehicleGeometry car = load_vehicle(kDir + "/car-offaxle-trailer.yaml");
  EXPECT_EQ(car.num_trailers(), 1u);
  EXPECT_GT(car.hitch_offset(1), 0.0);
  const VehicleGeometry bike = load_vehicle(kDir + "/bicycle.yaml");
  EXPECT_EQ(bike.num_trailers(), 0u);
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::string field;
  std::string rule_fragment;
};

const char* kTruck = "truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0.7854, max_steering_rate: 0.8}\n";

std::vector<BadCase> bad_cases() {
  const std::string name = "name: t\n";
  const std::string trailers = "trailers:\n  - {name: dolly, length: 3.9, hitch_offset: 0.0}\n";
  return {
      {"missing truck", name + trailers, "truck", "required"},
      {"missing wheelbase", name + "truck: {hitch_offset: 1.7, max_steering_angle: 0.7, max_steering_rate: 0.8}\n",
       "truck.wheelbase", "required"},
      {"missing name", std::string(kTruck), "name", "required"},
      {"not a number", name + "truck: {wheelbase: abc, hitch_offset: 1.7, max_steering_angle: 0.7, max_steering_rate: 0.8}\n",
       "truck.wheelbase", "must be a number"},
      {"NaN", name + kTruck + "trailers:\n  - {name: d, length: .nan, hitch_offset: 0}\n", "trailers[0].length",
       "finite"},
      {"Inf", name + "truck: {wheelbase: 4.6, hitch_offset: -.inf, max_steering_angle: 0.7, max_steering_rate: 0.8}\n",
       "truck.hitch_offset", "finite"},
      {"huge", name + kTruck + "trailers:\n  - {name: d, length: 1e400, hitch_offset: 0}\n", "trailers[0].length",
       "finite"},
      {"zero length", name + kTruck + "trailers:\n  - {name: d, length: 0, hitch_offset: 0}\n", "trailers[0].length",
       "> 0"},
      {"negative wheelbase", name + "truck: {wheelbase: -4.6, hitch_offset: 1.7, max_steering_angle: 0.7, max_steering_rate: 0.8}\n",
       "truck.wheelbase", "> 0"},
      {"negative rate", name + "truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0.7, max_steering_rate: -0.1}\n",
       "truck.max_steering_rate", ">= 0"},
      {"angle in degrees", name + "truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 45, max_steering_rate: 0.8}\n",
       "truck.max_steering_angle", "(0, pi/2)"},
      {"zero angle", name + "truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0, max_steering_rate: 0.8}\n",
       "truck.max_steering_angle", "(0, pi/2)"},
      {"trailers not a list", name + kTruck + "trailers: 3\n", "trailers", "list"},
      {"truck not a map", name + "truck: 4.6\n", "truck", "mapping"},
      {"degenerate equilibria", name + kTruck + "trailers:\n  - {name: d, length: 1e200, hitch_offset: 0}\n",
       "trailers", "circular equilibrium"},
      {"invalid yaml", "name: [unclosed\n", "<document>", "valid YAML"},
      {"empty", "", "<document>", "vehicle mapping"},
  };
}

TEST(Vehicle, EveryClassOfBadInputNamesFieldValueAndRule) {
  for (const BadCase& c : bad_cases()) {
    try {
      parse_vehicle(c.yaml, "bad.yaml");
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "bad.yaml") << c.what;
      EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
      EXPECT_NE(e.rule().find(c.rule_fragment), std::string::npos) << c.what << ": " << e.what();
      EXPECT_FALSE(e.value().empty()) << c.what;
    }
  }
}

TEST(Vehicle, UnknownKeysWarnButLoad) {
  std::vector<std::string> warnings;
  const std::string yaml = std::string("name: t\ncolour: red\n") + kTruck +
                           "trailers:\n  - {name: d, length: 3.9, hitch_offset: 0, mass: 900}\n";
  const VehicleGeometry v = parse_vehicle(yaml, "w.yaml", &warnings);
  EXPECT_EQ(v.num_trailers(), 1u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("colour"), std::string::npos);
  EXPECT_NE(warnings[1].find("trailers[0].mass"), std::string::npos);
}

TEST(Vehicle, UnreadableFileIsInputError) {
  EXPECT_THROW(load_vehicle("/nonexistent/vehicle.yaml"), InputError);
}

}  // namespace
}  // namespace trailercert
