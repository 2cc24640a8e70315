#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/util/numbers.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace mrg {

ParamField ParamField::realField(std::string name, std::string unit, std::string description,
                                 double* value, double min, double max) {
  ParamField f;
  f.name = std::move(name);
  f.unit = std::move(unit);
  f.description = std::move(description);
  f.kind = Kind::Real;
  f.real = value;
  f.min = min;
  f.max = max;
  return f;
}

ParamField ParamField::integerField(std::string name, std::string description, int* value,
                                    double min, double max) {
  ParamField f;
  f.name = std::move(name);
  f.description = std::move(description);
  f.kind = Kind::Integer;
  f.integer = value;
  f.min = min;
  f.max = max;
  return f;
}

ParamField ParamField::flagField(std::string name, std::string description, bool* value) {
  ParamField f;
  f.name = std::move(name);
  f.description = std::move(description);
  f.kind = Kind::Flag;
  f.flag = value;
  f.min = 0;
  f.max = 1;
  return f;
}

void ParamField::setNumber(double value) const {
  // A bound of +-1e300 means unbounded; +inf is accepted for an unbounded real ("no limit",
  // e.g. an unlimited visibility range).
  const bool unbounded_above = max >= 1e300;
  const bool allowed_infinity = kind == Kind::Real && std::isinf(value) && value > 0 && unbounded_above;
  if (!std::isfinite(value) && !allowed_infinity) {
    throw ParameterError("parameter '" + name + "': value is not a finite number");
  }
  if (value < min || (value > max && !allowed_infinity)) {
    std::ostringstream msg;
    msg << "parameter '" << name << "': " << value << " is outside [" << min << ", " << max << "]";
    throw ParameterError(msg.str());
  }
  switch (kind) {
    case Kind::Real: *real = value; break;
    case Kind::Integer:
      if (value != std::floor(value)) throw ParameterError("parameter '" + name + "': expected an integer");
      *integer = static_cast<int>(value);
      break;
    case Kind::Flag: *flag = value != 0.0; break;
  }
}

void ParamField::set(const std::string& text) const {
  if (kind == Kind::Flag) {
    if (text == "true" || text == "1" || text == "yes" || text == "on") { *flag = true; return; }
    if (text == "false" || text == "0" || text == "no" || text == "off") { *flag = false; return; }
    throw ParameterError("parameter '" + name + "': expected true or false, got '" + text + "'");
  }
  if (text == "inf" || text == "infinity") { setNumber(HUGE_VAL); return; }
  double value = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto res = std::from_chars(begin, end, value);
  if (text.empty() || res.ec != std::errc() || res.ptr != end) {
    throw ParameterError("parameter '" + name + "': '" + text + "' is not a number");
  }
  setNumber(value);
}

double ParamField::number() const {
  switch (kind) {
    case Kind::Real: return *real;
    case Kind::Integer: return *integer;
    case Kind::Flag: return *flag ? 1.0 : 0.0;
  }
  return 0.0;
}

std::string ParamField::valueString() const {
  if (kind == Kind::Flag) return *flag ? "true" : "false";
  if (kind == Kind::Integer) return std::to_string(*integer);
  if (std::isinf(*real)) return "inf";
  return shortestDecimal(*real);
}

std::string flagName(const std::string& param_name) {
  std::string flag = "--" + param_name;
  for (char& c : flag) if (c == '_') c = '-';
  return flag;
}

std::vector<std::string> applyFlags(const std::vector<ParamField>& fields,
                                    const std::vector<std::string>& args) {
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    std::string value;
    bool has_value = false;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_value = true;
    }
    const ParamField* match = nullptr;
    bool negated = false;
    for (const auto& f : fields) {
      if (arg == flagName(f.name)) match = &f;
      if (f.kind == ParamField::Kind::Flag && arg == "--no-" + flagName(f.name).substr(2)) {
        match = &f;
        negated = true;
      }
    }
    if (!match) {
      rest.push_back(args[i]);
      continue;
    }
    if (match->kind == ParamField::Kind::Flag && !has_value) {
      const bool next_is_bool = i + 1 < args.size() &&
          (args[i + 1] == "true" || args[i + 1] == "false");
      if (next_is_bool && !negated) {
        match->set(args[++i]);
      } else {
        *match->flag = !negated;
      }
      continue;
    }
    if (!has_value) {
      if (i + 1 >= args.size()) throw ParameterError(arg + ": missing value");
      value = args[++i];
    }
    match->set(value);
  }
  return rest;
}

std::string describeFields(const std::vector<ParamField>& fields) {
  std::ostringstream out;
  for (const auto& f : fields) {
    out << "  " << flagName(f.name) << " (" << f.valueString() << (f.unit.empty() ? "" : " ")
        << f.unit << "): " << f.description << "\n";
  }
  return out.str();
}

}  // namespace mrg
