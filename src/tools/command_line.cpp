#include "command_line.h"

#include <cstddef>
#include <filesystem>
#include <iostream>
#include <new>

#include <boost/program_options.hpp>

#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/graph_presets.h"

namespace mrg {

namespace po = boost::program_options;

namespace {

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

UsageError unknownOption(const std::string& token) {
  return UsageError("unknown option '" + token.substr(0, token.find('=')) + "' (see --help)");
}

}  // namespace

int runTool(int argc, char** argv, const std::string& name,
            const std::function<int(const std::vector<std::string>& args)>& body) {
  try {
    return body(std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + argc));
  } catch (const UsageError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::bad_alloc& e) {
    std::cerr << name << ": out of memory (" << e.what() << ")\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitFailure;
  } catch (...) {
    std::cerr << name << ": unknown error\n";
    return kExitFailure;
  }
}

std::vector<ToolFile> mapInputFiles(const std::string& option, const std::string& yaml_path) {
  std::vector<ToolFile> files = {{option, yaml_path}};
  if (yaml_path.empty()) return files;
  try {
    files.push_back({"the image of " + option, mapImagePath(yaml_path, loadMapMetadata(yaml_path))});
  } catch (const std::exception&) {
    // An unreadable map: loading it reports the problem.
  }
  return files;
}

namespace {

bool sameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec_a, ec_b;
  if (fs::exists(a, ec_a) && fs::exists(b, ec_b)) {
    std::error_code ec;
    if (fs::equivalent(a, b, ec)) return true;
  }
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec_a), ec_a);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec_b), ec_b);
  return !ec_a && !ec_b && ca == cb;
}

}  // namespace

void refuseOverwritingInputs(const std::vector<ToolFile>& outputs,
                             const std::vector<ToolFile>& inputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    const ToolFile& out = outputs[i];
    if (out.path.empty()) continue;
    const auto refuse = [&](const ToolFile& other) {
      throw UsageError(out.what + " " + out.path + " is the same file as " + other.what + " " +
                       other.path + ": refusing to overwrite it");
    };
    for (const ToolFile& in : inputs) {
      if (!in.path.empty() && sameFile(out.path, in.path)) refuse(in);
    }
    for (size_t j = 0; j < i; ++j) {
      if (!outputs[j].path.empty() && sameFile(out.path, outputs[j].path)) refuse(outputs[j]);
    }
  }
}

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

uint64_t parseSeed(const std::string& name, const std::string& text) {
  try {
    size_t used = 0;
    if (text.empty() || text[0] == '-') throw std::invalid_argument(text);
    const unsigned long long value = std::stoull(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    throw UsageError(name + ": '" + text + "' is not a non-negative integer");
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

void CommandLine::parse(const std::vector<std::string>& args) {
  given_.clear();

  // What each Boost option key stands for: the long name without "--" ("map", "robot-radius",
  // "no-nudge") or a one-letter "-x".
  struct Target {
    const Spec* spec = nullptr;             // a tool option or switch, else
    std::vector<const ParamField*> fields;  // the parameter fields of this flag
    bool is_switch = false;                 // takes no value (a switch, a Flag field's spelling)
    bool flag_value = true;                 // Flag fields: true for --name, false for --no-name
  };
  std::map<std::string, Target> targets;
  po::options_description description;
  const auto declare = [&](const std::string& key, bool is_switch) {
    const std::string boost_name = key.size() == 2 && key[0] == '-' ? "," + key.substr(1) : key;
    if (is_switch) {
      description.add_options()(boost_name.c_str(), "");
    } else {
      description.add_options()(boost_name.c_str(), po::value<std::string>());
    }
  };
  const auto addField = [&](const std::string& key, const ParamField& field, bool is_switch, bool flag_value) {
    Target& target = targets[key];
    if (!target.fields.empty() && target.is_switch != is_switch) {
      throw std::logic_error("CommandLine: parameter flag --" + key + " is both a flag and a number");
    }
    if (target.fields.empty()) declare(key, is_switch);
    target.fields.push_back(&field);
    target.is_switch = is_switch;
    target.flag_value = flag_value;
  };
  // The parameter flags first: a tool option of the same name is shadowed by them.
  for (const ParamField& field : fields_) {
    const std::string key = flagName(field.name).substr(2);
    if (field.kind == ParamField::Kind::Flag) {
      addField(key, field, true, true);
      addField("no-" + key, field, true, false);
    } else {
      addField(key, field, false, true);
    }
  }
  for (const Spec& spec : specs_) {
    std::string key;
    if (startsWith(spec.name, "--") && spec.name.size() > 2) {
      key = spec.name.substr(2);
    } else if (spec.name.size() == 2 && spec.name[0] == '-' && spec.name[1] != '-') {
      key = spec.name;
    } else {
      throw std::logic_error("CommandLine: option name '" + spec.name + "' is neither --name nor -x");
    }
    if (targets.count(key)) continue;  // a parameter flag or an earlier option of that name
    Target& target = targets[key];
    target.spec = &spec;
    target.is_switch = !spec.takes_value;
    declare(key, target.is_switch);
  }

  // Boost reads "--name value", "--name=value", "--switch" and positionals. The spellings it
  // has none for are read here, before Boost sees the token: a Flag field's "--name",
  // "--name=VALUE" and "--name true|false" (each becomes the switch --name or --no-name),
  // "--name=" (an empty value), a one-letter switch "-x" (without Boost's short-option
  // grouping) and "--" (an unknown option, as any other leftover).
  const auto readSpecial = [&](std::vector<std::string>& rest) -> std::vector<po::option> {
    const std::string token = rest.front();
    const bool is_long = startsWith(token, "--");
    const size_t eq = token.find('=');
    const std::string key = is_long ? token.substr(2, eq == std::string::npos ? eq : eq - 2) : token;
    const auto it = targets.find(key);
    po::option found;
    found.original_tokens.push_back(token);
    size_t used = 1;
    if (token == "--") {
      found.string_key = token;
    } else if (it == targets.end()) {
      return {};
    } else if (!is_long) {
      // Only "-x" is a one-letter switch: a word such as "out" (the value of "--out out") is
      // not the option of that name.
      if (!it->second.spec || token.size() != 2 || token[0] != '-') return {};
      found.string_key = key;  // "-x"
    } else if (!it->second.spec && it->second.is_switch && it->second.flag_value) {
      std::string text = "true";
      if (eq != std::string::npos) {
        text = token.substr(eq + 1);
      } else if (rest.size() > 1 && (rest[1] == "true" || rest[1] == "false")) {
        text = rest[1];
        found.original_tokens.push_back(text);
        used = 2;
      }
      bool value = true;
      for (const ParamField* field : it->second.fields) {
        ParamField probe = *field;  // ParamField::set's parsing and messages, without setting
        probe.flag = &value;
        try {
          probe.set(text);
        } catch (const ParameterError& e) {
          throw UsageError(e.what());
        }
      }
      found.string_key = value ? key : "no-" + key;
    } else if (!it->second.is_switch && eq != std::string::npos && eq + 1 == token.size()) {
      found.string_key = key;
      found.value.push_back("");
    } else {
      return {};
    }
    rest.erase(rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(used));
    return {found};
  };

  po::parsed_options parsed(&description);
  try {
    parsed = po::command_line_parser(args)
                 .options(description)
                 .style(po::command_line_style::allow_long | po::command_line_style::long_allow_adjacent |
                        po::command_line_style::long_allow_next)
                 .extra_style_parser(readSpecial)
                 .allow_unregistered()
                 .run();
  } catch (const po::invalid_command_line_syntax& e) {
    if (e.kind() == po::invalid_command_line_syntax::missing_parameter) {
      throw UsageError(e.get_option_name() + ": missing value");
    }
    throw unknownOption(e.get_option_name());  // a switch given "=value"
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }

  // The options in command-line order: readers run in that order and the last value wins.
  for (const po::option& o : parsed.options) {
    if (o.string_key.empty()) {  // a positional argument
      const std::string& arg = o.value.front();
      if (startsWith(arg, "-")) throw unknownOption(arg);
      if (!positionals_) throw UsageError("unexpected argument '" + arg + "' (see --help)");
      positionals_->push_back(arg);
      continue;
    }
    const auto it = targets.find(o.string_key);
    if (o.unregistered || it == targets.end()) throw unknownOption(o.original_tokens.front());
    const Target& target = it->second;
    try {
      if (target.spec && target.spec->takes_value) {
        given_[target.spec->name] = o.value.front();
        target.spec->read(o.value.front());
      } else if (target.spec) {
        *target.spec->flag = target.spec->flag_value;
        given_[target.spec->name] = "";
      } else {
        for (const ParamField* field : target.fields) {
          if (target.is_switch) {
            *field->flag = target.flag_value;
          } else {
            field->set(o.value.front());
          }
        }
      }
    } catch (const UsageError&) {
      throw;
    } catch (const ParameterError& e) {
      throw UsageError(e.what());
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

GuidanceProblemParams problemParamsFromPreset(const std::vector<std::string>& args) {
  const std::string model = peekOption(args, "--model", "exp1");
  // A preset name or a file's path; a bad file is bad input (the reader's error names it), not a
  // bad command line.
  std::error_code error;
  if (model != "exp1" && model != "exp2" && std::filesystem::exists(model, error)) {
    return GuidanceProblemParams::fromModelOption(model);
  }
  return readOptionValue("--model", [&] { return GuidanceProblemParams::fromModelOption(model); });
}

std::string applyGraphPresetAndConfig(const std::vector<std::string>& args,
                                      const std::vector<ParamField>& fields, CommandLine& command_line) {
  const std::string preset = peekOption(args, "--preset", "");
  const std::string config = peekOption(args, "--config", "");
  if (!preset.empty()) readOptionValue("--preset", [&] { return graphPreset(preset); });
  std::string used;
  if (config.empty()) {
    used = applyGraphPresetAndFile(preset, nullptr, fields);
  } else {
    const ParameterFile file = readParameterFile(config);
    used = applyGraphPresetAndFile(preset, &file, fields) + " + " + config;
  }
  command_line.option("--preset", [](const std::string&) {}).option("--config", [](const std::string&) {});
  return "preset " + used;
}

}  // namespace mrg
