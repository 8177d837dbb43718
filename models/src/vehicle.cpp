#include "trailercert/models/vehicle.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "trailercert/models/equilibrium.hpp"
#include "trailercert/models/input_error.hpp"

namespace trailercert {

InputError::InputError(std::string source, std::string field, std::string value, std::string rule)
    : std::runtime_error(source + ": " + field + " = " + value + ": " + rule),
      source_(std::move(source)), field_(std::move(field)), value_(std::move(value)),
      rule_(std::move(rule)) {}

double VehicleGeometry::length(std::size_t i) const {
  if (i == 1) return truck.wheelbase;
  if (i < 1 || i > trailers.size() + 1) throw std::out_of_range("VehicleGeometry::length index");
  return trailers[i - 2].length;
}

double VehicleGeometry::hitch_offset(std::size_t i) const {
  if (i == 1) return truck.hitch_offset;
  if (i < 1 || i > trailers.size() + 1) throw std::out_of_range("VehicleGeometry::hitch_offset index");
  return trailers[i - 2].hitch_offset;
}

double VehicleGeometry::max_curvature() const {
  return std::tan(truck.max_steering_angle) / truck.wheelbase;  // (2.12)
}

namespace {

// Shortest text that reads back as the same double (1.6, not 1.6000000000000001).
std::string format_value(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::string line_suffix(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

// Reads one vehicle file, collecting the field path of every value for messages.
class VehicleReader {
 public:
  VehicleReader(std::string source, std::vector<std::string>* warnings)
      : source_(std::move(source)), warnings_(warnings) {}

  VehicleGeometry read(const YAML::Node& root) {
    require_map(root, "<document>");
    warn_unknown(root, "", {"name", "truck", "trailers"});
    VehicleGeometry v;
    v.name = string_field(root, "name", "name");
    const YAML::Node truck = root["truck"];
    if (!truck) missing("truck");
    require_map(truck, "truck");
    warn_unknown(truck, "truck.",
                 {"wheelbase", "hitch_offset", "max_steering_angle", "max_steering_rate"});
    v.truck.wheelbase = number_field(truck, "wheelbase", "truck.wheelbase");
    v.truck.hitch_offset = number_field(truck, "hitch_offset", "truck.hitch_offset");
    v.truck.max_steering_angle = number_field(truck, "max_steering_angle", "truck.max_steering_angle");
    v.truck.max_steering_rate = number_field(truck, "max_steering_rate", "truck.max_steering_rate");

    const YAML::Node trailers = root["trailers"];
    if (trailers && !trailers.IsNull()) {
      if (!trailers.IsSequence()) {
        throw InputError(source_, "trailers", scalar_text(trailers),
                         "must be a list of {name, length, hitch_offset}" + line_suffix(trailers));
      }
      for (std::size_t i = 0; i < trailers.size(); ++i) {
        const std::string path = "trailers[" + std::to_string(i) + "]";
        const YAML::Node t = trailers[i];
        require_map(t, path);
        warn_unknown(t, path + ".", {"name", "length", "hitch_offset"});
        TrailerGeometry g;
        g.name = string_field(t, "name", path + ".name");
        g.length = number_field(t, "length", path + ".length");
        g.hitch_offset = number_field(t, "hitch_offset", path + ".hitch_offset");
        v.trailers.push_back(std::move(g));
      }
    }
    return v;
  }

 private:
  [[noreturn]] void missing(const std::string& path) const {
    throw InputError(source_, path, "<missing>", "is required");
  }

  void require_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) {
      throw InputError(source_, path, scalar_text(node), "must be a mapping" + line_suffix(node));
    }
  }

  static std::string scalar_text(const YAML::Node& node) {
    if (node.IsScalar()) return "'" + node.Scalar() + "'";
    if (node.IsSequence()) return "<list>";
    if (node.IsMap()) return "<mapping>";
    return "<null>";
  }

  void warn_unknown(const YAML::Node& map, const std::string& prefix,
                    const std::set<std::string>& known) const {
    if (warnings_ == nullptr) return;
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (known.count(key) == 0) {
        warnings_->push_back(source_ + ": " + prefix + key + ": unknown key, ignored" +
                             line_suffix(kv.first));
      }
    }
  }

  std::string string_field(const YAML::Node& map, const char* key, const std::string& path) const {
    const YAML::Node node = map[key];
    if (!node || node.IsNull()) missing(path);
    if (!node.IsScalar()) {
      throw InputError(source_, path, scalar_text(node), "must be a string" + line_suffix(node));
    }
    const std::string s = node.Scalar();
    if (s.empty()) throw InputError(source_, path, "''", "must not be empty" + line_suffix(node));
    return s;
  }

  // A finite decimal number.  YAML's .inf/.nan and C's inf/nan are all rejected as not finite.
  double number_field(const YAML::Node& map, const char* key, const std::string& path) const {
    const YAML::Node node = map[key];
    if (!node || node.IsNull()) missing(path);
    if (!node.IsScalar()) {
      throw InputError(source_, path, scalar_text(node), "must be a number" + line_suffix(node));
    }
    const std::string text = node.Scalar();
    std::string lowered;
    for (char c : text) lowered.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    for (const char* word : {".inf", "+.inf", "-.inf", ".nan", "nan", "inf", "+inf", "-inf",
                             "infinity", "+infinity", "-infinity", "+nan", "-nan"}) {
      if (lowered == word) {
        throw InputError(source_, path, "'" + text + "'", "must be a finite number" + line_suffix(node));
      }
    }
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      throw InputError(source_, path, "'" + text + "'", "must be a number" + line_suffix(node));
    }
    if (!std::isfinite(v) || errno == ERANGE) {
      throw InputError(source_, path, "'" + text + "'", "must be a finite number" + line_suffix(node));
    }
    return v;
  }

  std::string source_;
  std::vector<std::string>* warnings_;
};

}  // namespace

void validate_vehicle(const VehicleGeometry& v, const std::string& source) {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    throw InputError(source, field, format_value(value), rule);
  };
  auto finite = [&](const std::string& field, double value) {
    if (!std::isfinite(value)) fail(field, value, "must be a finite number");
  };
  finite("truck.wheelbase", v.truck.wheelbase);
  if (!(v.truck.wheelbase > 0.0)) fail("truck.wheelbase", v.truck.wheelbase, "must be > 0 (metres)");
  finite("truck.hitch_offset", v.truck.hitch_offset);
  finite("truck.max_steering_angle", v.truck.max_steering_angle);
  if (!(v.truck.max_steering_angle > 0.0 && v.truck.max_steering_angle < std::numbers::pi / 2)) {
    fail("truck.max_steering_angle", v.truck.max_steering_angle,
         "must lie in (0, pi/2) radians (a limit in degrees is a common mistake)");
  }
  finite("truck.max_steering_rate", v.truck.max_steering_rate);
  if (!(v.truck.max_steering_rate >= 0.0)) {
    fail("truck.max_steering_rate", v.truck.max_steering_rate, "must be >= 0 (rad/s)");
  }
  for (std::size_t i = 0; i < v.trailers.size(); ++i) {
    const std::string path = "trailers[" + std::to_string(i) + "]";
    finite(path + ".length", v.trailers[i].length);
    if (!(v.trailers[i].length > 0.0)) fail(path + ".length", v.trailers[i].length, "must be > 0 (metres)");
    finite(path + ".hitch_offset", v.trailers[i].hitch_offset);
  }

  // kappa_max must be representable: alpha_max close to pi/2 with a tiny wheelbase overflows.
  const double kappa_max = v.max_curvature();
  if (!(std::isfinite(kappa_max) && kappa_max > 0.0)) {
    fail("truck.max_steering_angle", v.truck.max_steering_angle,
         "gives a curvature limit tan(alpha_max)/L1 that is not a positive finite number");
  }
  // The domain of definition (2.21) always holds at the straight configuration (every C_i = 1),
  // so it is never empty for finite lengths; what can degenerate is the set of circular
  // equilibria inside it, whose curvature interval (0, limit) must not be empty.
  if (v.num_trailers() > 0) {
    const double limit = equilibrium_curvature_limit(v);
    if (!(limit > 0.0)) {
      fail("trailers", limit,
           "the set of circular equilibrium configurations is empty (curvature limit is 0: the "
           "squared lengths overflow or cancel)");
    }
  }
}

VehicleGeometry parse_vehicle(const std::string& yaml_text, const std::string& source,
                              std::vector<std::string>* warnings) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "<document>", "<unparsable>",
                     "must be valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1) +
                         ", column " + std::to_string(e.mark.column + 1));
  }
  if (!root || root.IsNull()) throw InputError(source, "<document>", "<empty>", "must be a vehicle mapping");
  VehicleGeometry v = VehicleReader(source, warnings).read(root);
  validate_vehicle(v, source);
  return v;
}

VehicleGeometry load_vehicle(const std::filesystem::path& file, std::vector<std::string>* warnings) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "<file>", "<unreadable>", "must be a readable file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_vehicle(text.str(), file.string(), warnings);
}

bool same_kinematics(const VehicleGeometry& a, const VehicleGeometry& b) {
  if (a.truck.wheelbase != b.truck.wheelbase || a.truck.hitch_offset != b.truck.hitch_offset ||
      a.num_trailers() != b.num_trailers()) {
    return false;
  }
  for (std::size_t i = 0; i < a.num_trailers(); ++i) {
    if (a.trailers[i].length != b.trailers[i].length) return false;
    if (i + 1 < a.num_trailers() && a.trailers[i].hitch_offset != b.trailers[i].hitch_offset) return false;
  }
  return true;
}

}  // namespace trailercert
