#include "lib/ros_params.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <ros/console.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "multi_robot_guidance/guidance/policy_solving.h"

namespace mrg_ros {

namespace {

const char* typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a number";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "of an unsupported type";
  }
}

// One field from one XmlRpc value; ParamField does the parsing and range checks.
void applyValue(const mrg::ParamField& field, XmlRpc::XmlRpcValue& value) {
  using Kind = mrg::ParamField::Kind;
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      field.set(static_cast<std::string>(value));
      return;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      if (field.kind != Kind::Flag) throw mrg::ParameterError("expected a number, got a boolean");
      *field.flag = static_cast<bool>(value);
      return;
    case XmlRpc::XmlRpcValue::TypeInt: {
      const int v = static_cast<int>(value);
      if (field.kind == Kind::Flag && v != 0 && v != 1) {
        throw mrg::ParameterError("expected true or false, got " + std::to_string(v));
      }
      field.setNumber(v);
      return;
    }
    case XmlRpc::XmlRpcValue::TypeDouble:
      if (field.kind == Kind::Flag) throw mrg::ParameterError("expected true or false, got a number");
      field.setNumber(static_cast<double>(value));
      return;
    default:
      throw mrg::ParameterError(std::string("expected ") +
                                (field.kind == Kind::Flag ? "true or false" : "a number") +
                                ", got " + typeName(value));
  }
}

}  // namespace

void writeParams(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields) {
  using Kind = mrg::ParamField::Kind;
  for (const mrg::ParamField& field : fields) {
    switch (field.kind) {
      case Kind::Real:
        if (std::isinf(*field.real)) {
          nh.setParam(field.name, field.valueString());
        } else {
          nh.setParam(field.name, *field.real);
        }
        break;
      case Kind::Integer: nh.setParam(field.name, *field.integer); break;
      case Kind::Flag: nh.setParam(field.name, *field.flag); break;
    }
  }
}

std::string describeParams(const std::vector<mrg::ParamField>& fields) {
  std::ostringstream out;
  for (const mrg::ParamField& f : fields) {
    out << "  " << f.name << " = " << f.valueString() << (f.unit.empty() ? "" : " ") << f.unit
        << "\n";
  }
  return out.str();
}

mrg::ParameterError paramError(const ros::NodeHandle& nh, const std::string& name,
                               const std::string& what) {
  return mrg::ParameterError("ROS parameter " + nh.resolveName(name) + ": " + what);
}

std::vector<std::string> OwnParams::fromCommandLine(int argc, char** argv) {
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t assign = arg.find(":=");
    // "_name:=value" is a private parameter; "__name:=" and "name:=" are ROS remappings.
    if (assign == std::string::npos || arg.size() < 2 || arg[0] != '_' || arg[1] == '_') continue;
    names.push_back(arg.substr(1, assign - 1));
  }
  return names;
}

OwnParams::OwnParams(ros::NodeHandle pnh, std::vector<std::string> command_line,
                     std::vector<std::string> status)
    : pnh_(std::move(pnh)), command_line_(std::move(command_line)), status_(std::move(status)) {
  for (const std::string& name : status_) pnh_.deleteParam(name);
}

OwnParams::~OwnParams() {
  for (const auto* names : {&status_, &command_line_}) {
    for (const std::string& name : *names) pnh_.deleteParam(name);
  }
}

void OwnParams::addStatus(const std::string& name) { status_.push_back(name); }

void NodeParams::fields(const std::vector<mrg::ParamField>& fields) {
  for (const mrg::ParamField& field : fields) {
    known_.insert(field.name);
    XmlRpc::XmlRpcValue value;
    if (!nh_.getParam(field.name, value)) continue;
    try {
      applyValue(field, value);
    } catch (const std::exception& e) {
      // ParamField's messages start "parameter 'name': "; the resolved ROS name replaces that.
      std::string what = e.what();
      const std::string prefix = "parameter '" + field.name + "': ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      throw paramError(nh_, field.name, what);
    }
  }
}

std::string NodeParams::string(const std::string& name, const std::string& default_value) {
  known_.insert(name);
  XmlRpc::XmlRpcValue value;
  if (!nh_.getParam(name, value)) return default_value;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString) {
    throw paramError(nh_, name, std::string("expected a string, got ") + typeName(value));
  }
  return static_cast<std::string>(value);
}

std::string NodeParams::requiredString(const std::string& name) {
  const std::string value = string(name, "");
  if (value.empty()) throw paramError(nh_, name, "is not set");
  return value;
}

bool NodeParams::boolean(const std::string& name, bool default_value) {
  known_.insert(name);
  XmlRpc::XmlRpcValue value;
  if (!nh_.getParam(name, value)) return default_value;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return static_cast<bool>(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    const int v = static_cast<int>(value);
    if (v == 0 || v == 1) return v == 1;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string s = static_cast<std::string>(value);
    if (s == "true") return true;
    if (s == "false") return false;
  }
  throw paramError(nh_, name, std::string("expected true or false, got ") + typeName(value));
}

int NodeParams::integer(const std::string& name, int default_value, int min, int max) {
  int v = default_value;
  mrg::ParamField field = mrg::ParamField::integerField(name, "", &v, min, max);
  fields({field});
  return v;
}

double NodeParams::number(const std::string& name, double default_value, double min,
                          double max) {
  double v = default_value;
  mrg::ParamField field = mrg::ParamField::realField(name, "", "", &v, min, max);
  fields({field});
  return v;
}

std::vector<mrg::VertexId> NodeParams::goals(const std::string& name, size_t num_vertices) {
  known_.insert(name);
  const std::string resolved = "ROS parameter " + nh_.resolveName(name);
  XmlRpc::XmlRpcValue value;
  if (!nh_.getParam(name, value)) return mrg::parseGoalList("all", num_vertices, resolved);
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return mrg::parseGoalList(static_cast<std::string>(value), num_vertices, resolved);
    case XmlRpc::XmlRpcValue::TypeInt:
      return mrg::parseGoalList(std::to_string(static_cast<int>(value)), num_vertices, resolved);
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::string list;
      for (int i = 0; i < value.size(); ++i) {
        if (value[i].getType() != XmlRpc::XmlRpcValue::TypeInt) {
          throw paramError(nh_, name, "element " + std::to_string(i) +
                                          " is not an integer vertex id");
        }
        list += std::to_string(static_cast<int>(value[i])) + ",";
      }
      return mrg::parseGoalList(list, num_vertices, resolved);
    }
    default:
      throw paramError(nh_, name, "expected \"all\", a list of vertex ids or \"3,7,12\", got " +
                                      std::string(typeName(value)));
  }
}

bool NodeParams::has(const std::string& name) {
  known_.insert(name);
  return nh_.hasParam(name);
}

void NodeParams::known(const std::string& name) { known_.insert(name); }

std::vector<std::string> NodeParams::warnUnknown() const {
  std::vector<std::string> all;
  if (!nh_.getParamNames(all)) return {};
  const std::string prefix = nh_.getNamespace() + "/";
  std::vector<std::string> unknown;
  for (const std::string& full : all) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string name = full.substr(prefix.size());
    bool is_known = known_.count(name) > 0;
    for (const std::string& k : known_) {
      if (!k.empty() && k.back() == '/' && name.rfind(k, 0) == 0) is_known = true;
    }
    if (!is_known) unknown.push_back(name);
  }
  std::sort(unknown.begin(), unknown.end());
  if (!unknown.empty()) {
    std::string names;
    for (const std::string& k : known_) names += (names.empty() ? "" : ", ") + k;
    for (const std::string& name : unknown) {
      ROS_WARN("%s is not a parameter of this node and is ignored (misspelt?); it knows: %s",
               (prefix + name).c_str(), names.c_str());
    }
  }
  return unknown;
}

}  // namespace mrg_ros
