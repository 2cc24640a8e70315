// print_parameters: every parameter field list of the core as JSON, for the generated parameter
// tables (docs/nodes.md, docs/tools.md) and config/*.yaml (scripts/generate_parameter_docs.py).
//
//   print_parameters          prints the JSON document on stdout, exit 0
//   print_parameters --help   prints the usage, exit 0
//   anything else             the usage on stderr, exit 2
//
// The document is a list of {"struct", "preset", "fields": [{"name", "kind", "unit", "default",
// "default_text", "min", "max", "description"}]}: one entry per parameter struct, and one per
// preset for a struct that has presets (ModelParams: exp1, exp2). "kind" is real, integer or
// flag; "default" is the value of a default-constructed struct (or the preset) as a JSON number
// or boolean, null when it is not finite ("default_text" then says "inf"); "min" and "max" are
// the inclusive bounds, null where unbounded.
//
// The command line is read by hand (one optional argument), not with the tools' shared reader.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/fleet/fleet_domain.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/person_track.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/topology/graph_sanity.h"
#include "multi_robot_guidance/topology/topological_map.h"
#include "multi_robot_guidance/util/numbers.h"
#include "multi_robot_guidance/util/parameters.h"

namespace {

constexpr int kExitUsage = 2;  // as every tool: 2 for a bad command line

const char* kUsage =
    "usage: print_parameters [--help]\n"
    "Prints every parameter field list (GraphBuilderParams, PreprocessParams, GraphSanityParams,\n"
    "ModelParams per preset, ValueIterationParams, EpisodeOptions, PersonTrackParams, FleetParams\n"
    "(its aamas2015 preset), UctParams, GuidanceUctParams) as JSON: struct, preset and per field\n"
    "name, kind, unit, default, min, max, description.\n";

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* hex = "0123456789abcdef";
          out += "\\u00";
          out += hex[(c >> 4) & 0xf];
          out += hex[c & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return mrg::shortestDecimal(value);
}

std::string jsonBound(double value) {
  return std::fabs(value) >= 1e300 ? "null" : jsonNumber(value);
}

const char* kindName(mrg::ParamField::Kind kind) {
  switch (kind) {
    case mrg::ParamField::Kind::Real: return "real";
    case mrg::ParamField::Kind::Integer: return "integer";
    case mrg::ParamField::Kind::Flag: return "flag";
  }
  return "real";
}

// One entry of the list; `fields` point into a struct that outlives the call.
void printStruct(std::ostream& out, bool first, const std::string& name, const std::string& preset,
                 const std::vector<mrg::ParamField>& fields) {
  out << (first ? "" : ",\n") << "  {\"struct\": " << jsonString(name)
      << ", \"preset\": " << (preset.empty() ? "null" : jsonString(preset)) << ", \"fields\": [";
  for (size_t i = 0; i < fields.size(); ++i) {
    const mrg::ParamField& f = fields[i];
    std::string value;
    if (f.kind == mrg::ParamField::Kind::Flag) {
      value = *f.flag ? "true" : "false";
    } else if (f.kind == mrg::ParamField::Kind::Integer) {
      value = std::to_string(*f.integer);
    } else {
      value = jsonNumber(*f.real);
    }
    out << (i ? "," : "") << "\n    {\"name\": " << jsonString(f.name)
        << ", \"kind\": \"" << kindName(f.kind) << "\", \"unit\": " << jsonString(f.unit)
        << ", \"default\": " << value << ", \"default_text\": " << jsonString(f.valueString())
        << ", \"min\": " << jsonBound(f.min) << ", \"max\": " << jsonBound(f.max)
        << ", \"description\": " << jsonString(f.description) << "}";
  }
  out << "\n  ]}";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (argc > 1) {
    std::cerr << "print_parameters: unexpected argument '" << argv[1] << "'\n" << kUsage;
    return kExitUsage;
  }
  mrg::GraphBuilderParams builder;
  mrg::PreprocessParams preprocess;
  mrg::GraphSanityParams sanity;
  mrg::ModelParams exp1 = mrg::ModelParams::preset("exp1");
  mrg::ModelParams exp2 = mrg::ModelParams::preset("exp2");
  mrg::ValueIterationParams value_iteration;
  mrg::EpisodeOptions episode;
  mrg::FleetParams fleet = mrg::FleetParams::preset("aamas2015");
  mrg::UctParams uct;
  mrg::GuidanceUctParams guidance_uct;
  mrg::PersonTrackParams person_track;

  std::ostream& out = std::cout;
  out << "[\n";
  printStruct(out, true, "GraphBuilderParams", "", builder.fields());
  printStruct(out, false, "PreprocessParams", "", preprocess.fields());
  printStruct(out, false, "GraphSanityParams", "", sanity.fields());
  printStruct(out, false, "ModelParams", "exp1", exp1.fields());
  printStruct(out, false, "ModelParams", "exp2", exp2.fields());
  printStruct(out, false, "ValueIterationParams", "", value_iteration.fields());
  printStruct(out, false, "EpisodeOptions", "", episode.fields());
  printStruct(out, false, "PersonTrackParams", "", person_track.fields());
  printStruct(out, false, "FleetParams", "", fleet.fields());  // one preset: its values are the defaults
  printStruct(out, false, "UctParams", "", uct.fields());
  printStruct(out, false, "GuidanceUctParams", "", guidance_uct.fields());
  out << "\n]\n";
  return out.good() ? 0 : 1;
}
