#pragma once
// Named numeric parameters: each parameter struct lists its fields once (name, unit, meaning,
// bounds), and the outer layers (command-line flags, ROS parameters, README tables) are filled
// from that list, so adding a field to a struct exposes it everywhere.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrg {

struct ParameterError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct ParamField {
  enum class Kind { Real, Integer, Flag };
  std::string name;         // snake_case; the flag is --name with '_' as '-', the ROS param ~name
  std::string unit;         // "m", "m^2", "rad", "" ...
  std::string description;  // one line
  Kind kind = Kind::Real;
  double* real = nullptr;   // Kind::Real
  int* integer = nullptr;   // Kind::Integer
  bool* flag = nullptr;     // Kind::Flag
  double min = -1e300;      // inclusive bounds, checked by set()
  double max = 1e300;

  static ParamField realField(std::string name, std::string unit, std::string description,
                              double* value, double min = -1e300, double max = 1e300);
  static ParamField integerField(std::string name, std::string description, int* value,
                                 double min = -1e300, double max = 1e300);
  static ParamField flagField(std::string name, std::string description, bool* value);

  // Parses and range-checks `text`; throws ParameterError naming the parameter.
  void set(const std::string& text) const;
  void setNumber(double value) const;
  double number() const;
  std::string valueString() const;
};

// The flag spelling of a parameter name: "split_region_size" -> "--split-region-size".
std::string flagName(const std::string& param_name);

// Applies "--flag value" / "--flag=value" / "--flag" (for Flag kind: true) / "--no-flag" pairs
// from argv to `fields`; arguments that match no field are returned in order. Throws
// ParameterError for a bad value. The tools read the same spellings with their command-line
// reader (src/tools/command_line.h, on Boost.Program_options); this applies a list of flags to
// fields directly (the tests of the parameter structs).
std::vector<std::string> applyFlags(const std::vector<ParamField>& fields,
                                    const std::vector<std::string>& args);

// "name = value unit" lines, for logs and --help.
std::string describeFields(const std::vector<ParamField>& fields);

}  // namespace mrg
