// The one exception type for bad user input, shared by every module.  The command line maps it
// to exit code 2 and prints what(), which always names where, what and which rule.
#pragma once

#include <stdexcept>
#include <string>

namespace trailercert {

class InputError : public std::runtime_error {
 public:
  // source: file (or "<string>"), field: path such as "trailers[1].length", value: as written,
  // rule: what the value must satisfy.
  InputError(std::string source, std::string field, std::string value, std::string rule);

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string source_, field_, value_, rule_;
};

}  // namespace trailercert
