#include "lib/ros_params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <ros/console.h>
#include <xmlrpcpp/XmlRpcValue.h>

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

void readParams(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields) {
  for (const mrg::ParamField& field : fields) {
    XmlRpc::XmlRpcValue value;
    if (!nh.getParam(field.name, value)) continue;
    try {
      applyValue(field, value);
    } catch (const std::exception& e) {
      // ParamField's messages start "parameter 'name': "; replace that with the full ROS name.
      std::string what = e.what();
      const std::string prefix = "parameter '" + field.name + "': ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      throw mrg::ParameterError("ROS parameter " + nh.resolveName(field.name) + ": " + what);
    }
  }
}

void readParamsOrExit(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields) {
  try {
    readParams(nh, fields);
  } catch (const mrg::ParameterError& e) {
    ROS_FATAL("%s", e.what());
    ros::shutdown();
    std::exit(1);
  }
}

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

std::string stringParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return default_value;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString) {
    throw mrg::ParameterError("ROS parameter " + nh.resolveName(name) + ": expected a string, got " +
                              typeName(value));
  }
  return static_cast<std::string>(value);
}

bool boolParam(const ros::NodeHandle& nh, const std::string& name, bool default_value) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return default_value;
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
  throw mrg::ParameterError("ROS parameter " + nh.resolveName(name) +
                            ": expected true or false, got " + typeName(value));
}

}  // namespace mrg_ros
