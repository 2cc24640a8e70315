#include "command_line.h"

namespace mrg {

namespace {

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

}  // namespace

bool wantsHelp(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") return true;
  }
  return false;
}

std::string peekOption(const std::vector<std::string>& args, const std::string& name,
                       const std::string& fallback) {
  std::string value = fallback;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == name) {
      if (i + 1 >= args.size()) throw UsageError(name + ": missing value");
      value = args[i + 1];
    } else if (startsWith(args[i], name + "=")) {
      value = args[i].substr(name.size() + 1);
    }
  }
  return value;
}

int parseInteger(const std::string& name, const std::string& text) {
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    throw UsageError(name + ": '" + text + "' is not an integer");
  }
}

CommandLine& CommandLine::option(const std::string& name, std::string* value) {
  return option(name, [value](const std::string& text) { *value = text; });
}

CommandLine& CommandLine::option(const std::string& name, Reader read) {
  Spec spec;
  spec.name = name;
  spec.takes_value = true;
  spec.read = std::move(read);
  specs_.push_back(std::move(spec));
  return *this;
}

CommandLine& CommandLine::flag(const std::string& name, bool* value, bool value_when_given) {
  Spec spec;
  spec.name = name;
  spec.flag = value;
  spec.flag_value = value_when_given;
  specs_.push_back(std::move(spec));
  return *this;
}

CommandLine& CommandLine::params(const std::vector<ParamField>& fields) {
  fields_.insert(fields_.end(), fields.begin(), fields.end());
  return *this;
}

CommandLine& CommandLine::positionals(std::vector<std::string>* values) {
  positionals_ = values;
  return *this;
}

const CommandLine::Spec* CommandLine::find(const std::string& name) const {
  for (const Spec& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

void CommandLine::parse(const std::vector<std::string>& args) {
  given_.clear();
  // The parameter flags first: applyFlags takes them from any position and leaves the rest,
  // in order, for the tool's own options.
  const std::vector<std::string> rest = applyFlags(fields_, args);
  for (size_t i = 0; i < rest.size(); ++i) {
    std::string arg = rest[i];
    std::string value;
    bool has_value = false;
    const auto eq = arg.find('=');
    if (startsWith(arg, "--") && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_value = true;
    }
    const Spec* spec = find(arg);
    if (spec && spec->takes_value) {
      if (!has_value) {
        if (i + 1 >= rest.size()) throw UsageError(arg + ": missing value");
        value = rest[++i];
      }
      given_[arg] = value;
      spec->read(value);
    } else if (spec && !has_value) {
      *spec->flag = spec->flag_value;
      given_[arg] = "";
    } else if (startsWith(arg, "-")) {
      throw UsageError("unknown option '" + arg + "' (see --help)");
    } else if (positionals_) {
      positionals_->push_back(arg);
    } else {
      throw UsageError("unexpected argument '" + arg + "' (see --help)");
    }
  }
}

bool CommandLine::given(const std::string& name) const { return given_.count(name) > 0; }

void CommandLine::require(const std::string& name, const std::string& context) const {
  const auto it = given_.find(name);
  if (it == given_.end() || it->second.empty()) {
    throw UsageError(name + " is required" + (context.empty() ? "" : " " + context) + " (see --help)");
  }
}

}  // namespace mrg
