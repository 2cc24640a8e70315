#pragma once
// One command-line reader for the tools in src/tools, on Boost.Program_options: the ParamField
// flags of the parameter structs, the tool's own "--name value" / "--name=value" options and
// "--name" switches, positional arguments, required options, and an error naming anything left
// over; and runTool, the one mapping of what a tool throws to its exit status. Reading the
// command line in one place keeps the spellings, the messages and the exit statuses the same in
// every tool.
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

// Exit statuses of every tool: 1 for bad input or output (a file, a value in it), 2 for a bad
// command line.
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// A bad command line (unknown option, missing value, missing required option, bad value of a
// tool option or of a parameter flag). runTool prints "TOOL: what()" and exits with kExitUsage.
// It is a ParameterError (a bad value given to the tool), so a bad parameter-flag value is still
// the ParameterError that ParamField::set reports, with the same message.
struct UsageError : ParameterError {
  using ParameterError::ParameterError;
};

// Runs `body` on argv without the program name and returns its status; what it throws becomes
// "NAME: message" on stderr and the status of every tool: UsageError -> kExitUsage; any other
// exception (bad input: ParameterError, FileError, MapLoadError, ...) -> kExitFailure;
// std::bad_alloc -> "NAME: out of memory (...)" and kExitFailure.
int runTool(int argc, char** argv, const std::string& name,
            const std::function<int(const std::vector<std::string>& args)>& body);

// True when "--help" or "-h" is among the arguments: the tools that print their usage before
// reading anything else (so --help works even with an otherwise bad command line) ask this.
bool wantsHelp(const std::vector<std::string>& args);

// The value of the last "--name value" / "--name=value" in `args`, else `fallback`; for an
// option that has to be known before the others are read (a model preset that the parameter
// flags then change field by field). Throws UsageError "--name: missing value" when "--name" is
// the last argument.
std::string peekOption(const std::vector<std::string>& args, const std::string& name,
                       const std::string& fallback);

// `read()` (e.g. ModelParams::preset of an option's value), with a ParameterError it throws
// turned into the UsageError "OPTION: message": a bad value of a tool option is a bad command
// line.
template <typename Read>
auto readOptionValue(const std::string& option, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const UsageError&) {
    throw;
  } catch (const ParameterError& e) {
    throw UsageError(option + ": " + e.what());
  }
}

// The guidance problem's parameters as the tools read them: the preset or model parameter file
// named by --model (default exp1; GuidanceProblemParams::fromModelOption: a value that is
// neither is a UsageError, a bad file the reader's error naming it) comes first, so that the
// field flags given to CommandLine::params(result.fields()) (--max-robots, --gaussian-variance
// ...) change it.
GuidanceProblemParams problemParamsFromPreset(const std::vector<std::string>& args);

// A file a tool reads or writes, with the option (or argument) that named it, for messages:
// {"--map", "maps/a.yaml"}, {"the image of --map", "maps/a.pgm"}.
struct ToolFile {
  std::string what;
  std::string path;
};

// The map YAML given as `option` and the image it names (resolved as loadMap does), both inputs
// that an output must not replace. Only the YAML when it cannot be read (loading the map then
// reports why).
std::vector<ToolFile> mapInputFiles(const std::string& option, const std::string& yaml_path);

// Throws UsageError "OUTPUT_WHAT PATH is the same file as INPUT_WHAT PATH: refusing to
// overwrite it" when an output is the same file as an input (or as another output): the same
// path after resolving ".", ".." and links (std::filesystem::weakly_canonical), or, for files
// that exist, the same file (std::filesystem::equivalent: hard links). Empty paths are skipped.
// Every tool that writes files calls this before reading or writing anything.
void refuseOverwritingInputs(const std::vector<ToolFile>& outputs,
                             const std::vector<ToolFile>& inputs);

// `text` as a whole int (std::stoi, nothing left over), else UsageError
// "NAME: 'TEXT' is not an integer". Range checks, with the tool's own message, are the caller's.
int parseInteger(const std::string& name, const std::string& text);
// `text` as a whole non-negative 64-bit integer (a seed), else UsageError
// "NAME: 'TEXT' is not a non-negative integer".
uint64_t parseSeed(const std::string& name, const std::string& text);

class CommandLine;

// The graph tools' --preset NAME and --config FILE (build_graph, check_graph): the preset
// (default: the file's `preset:`, else paper) and then the file's values are set on `fields`
// before `command_line` reads the parameter flags, which therefore win; both options are
// registered on `command_line` so that its parse() accepts them. An unknown preset name is a
// UsageError; a file that cannot be read or holds an unknown name or a bad value is the
// FileError / ParameterError naming it. Returns "preset NAME" or "preset NAME + FILE" for the
// log.
std::string applyGraphPresetAndConfig(const std::vector<std::string>& args,
                                      const std::vector<ParamField>& fields, CommandLine& command_line);

class CommandLine {
 public:
  using Reader = std::function<void(const std::string& value)>;

  // "--name value" or "--name=value"; the last one given wins.
  CommandLine& option(const std::string& name, std::string* value);
  // The same, with the value handed to `read` (which may throw UsageError or ParameterError for
  // a bad value), in the order the options appear on the command line.
  CommandLine& option(const std::string& name, Reader read);
  // "--name" (or a one-letter "-x") alone sets *value = value_when_given; "--name=..." is an
  // unknown option.
  CommandLine& flag(const std::string& name, bool* value, bool value_when_given = true);
  // ParamField flags, in any position: "--field-name value" / "--field-name=value", for a Flag
  // field "--field-name" (true), "--field-name true|false", "--field-name=VALUE" and
  // "--no-field-name". May be called for several structs; a tool option of the same name as a
  // field is shadowed by the field (and a name shared by fields sets all of them).
  CommandLine& params(const std::vector<ParamField>& fields);
  // Arguments not starting with '-' are collected here; without this they are an error.
  CommandLine& positionals(std::vector<std::string>* values);

  // Reads `args` (argv without the program name) in order. Throws UsageError for a bad parameter
  // value (the ParameterError message of ParamField::set), for "--name: missing value",
  // "unknown option '--name' (see --help)" and "unexpected argument 'X' (see --help)".
  void parse(const std::vector<std::string>& args);

  // Whether option or flag `name` appeared in the last parse().
  bool given(const std::string& name) const;
  // Throws UsageError "NAME is required[ CONTEXT] (see --help)" unless option `name` was given
  // with a non-empty value ("--out=" is as good as no --out).
  void require(const std::string& name, const std::string& context = "") const;

 private:
  struct Spec {
    std::string name;
    bool takes_value = false;
    Reader read;                // takes_value
    bool* flag = nullptr;       // !takes_value
    bool flag_value = true;
  };

  std::vector<Spec> specs_;
  std::vector<ParamField> fields_;
  std::vector<std::string>* positionals_ = nullptr;
  std::map<std::string, std::string> given_;  // name -> last value ("" for a flag)
};

}  // namespace mrg
