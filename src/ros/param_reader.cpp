#include <online_coverage/ros/param_reader.h>

#include <ros/console.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace online_coverage
{
namespace params
{
namespace
{
using XmlRpc::XmlRpcValue;

[[noreturn]] void mismatch(const std::string& name, const std::string& expected, const XmlRpcValue& value)
{
  throw std::invalid_argument("parameter " + name + ": expected " + expected + ", found " + describe(value));
}

// XmlRpcValue's const conversions assert the type; every caller below has checked it first.
double number(const XmlRpcValue& v, const std::string& name, const std::string& expected)
{
  if (v.getType() == XmlRpcValue::TypeInt)
    return static_cast<double>(static_cast<const int&>(v));
  if (v.getType() == XmlRpcValue::TypeDouble && !std::isnan(static_cast<const double&>(v)))
    return static_cast<const double&>(v);
  mismatch(name, expected, v);
}

void checkList(const XmlRpcValue& v, const std::string& name, const std::string& expected, std::size_t size)
{
  if (v.getType() != XmlRpcValue::TypeArray || (size > 0 && static_cast<std::size_t>(v.size()) != size))
    mismatch(name, expected, v);
}

std::string listOf(const char* what, std::size_t size)
{
  return size > 0 ? "a list of " + std::to_string(size) + " " + what : std::string("a list of ") + what;
}
}  // namespace

std::string describe(const XmlRpcValue& v)
{
  std::ostringstream out;
  switch (v.getType())
  {
    case XmlRpcValue::TypeBoolean:
      out << "the boolean " << (static_cast<const bool&>(v) ? "true" : "false");
      break;
    case XmlRpcValue::TypeInt:
      out << "the integer " << static_cast<const int&>(v);
      break;
    case XmlRpcValue::TypeDouble:
      out << "the double " << static_cast<const double&>(v);
      break;
    case XmlRpcValue::TypeString:
    {
      const std::string& s = static_cast<const std::string&>(v);
      out << "the string '" << (s.size() > 40 ? s.substr(0, 40) + "..." : s) << "'";
      break;
    }
    case XmlRpcValue::TypeArray:
      out << "a list of " << v.size() << (v.size() == 1 ? " value" : " values");
      break;
    case XmlRpcValue::TypeStruct:
      out << "a namespace of " << v.size() << (v.size() == 1 ? " parameter" : " parameters");
      break;
    case XmlRpcValue::TypeDateTime:
      out << "a date";
      break;
    case XmlRpcValue::TypeBase64:
      out << "binary data";
      break;
    default:
      out << "no value";
  }
  return out.str();
}

template <>
double convert<double>(const XmlRpcValue& v, const std::string& name, std::size_t)
{
  return number(v, name, "a number");
}

template <>
int convert<int>(const XmlRpcValue& v, const std::string& name, std::size_t)
{
  if (v.getType() != XmlRpcValue::TypeInt)
    mismatch(name, "an integer", v);
  return static_cast<const int&>(v);
}

template <>
bool convert<bool>(const XmlRpcValue& v, const std::string& name, std::size_t)
{
  if (v.getType() != XmlRpcValue::TypeBoolean)
    mismatch(name, "a boolean (true or false)", v);
  return static_cast<const bool&>(v);
}

template <>
std::string convert<std::string>(const XmlRpcValue& v, const std::string& name, std::size_t)
{
  if (v.getType() != XmlRpcValue::TypeString)
    mismatch(name, "a string", v);
  return static_cast<const std::string&>(v);
}

template <>
std::vector<double> convert<std::vector<double>>(const XmlRpcValue& v, const std::string& name, std::size_t size)
{
  const std::string expected = listOf("numbers", size);
  checkList(v, name, expected, size);
  std::vector<double> out;
  for (int k = 0; k < v.size(); ++k)
  {
    const XmlRpcValue& e = v[k];
    if (e.getType() != XmlRpcValue::TypeInt && e.getType() != XmlRpcValue::TypeDouble)
      throw std::invalid_argument("parameter " + name + ": expected " + expected + ", found " + describe(e) +
                                  " at index " + std::to_string(k));
    out.push_back(number(e, name + "[" + std::to_string(k) + "]", "a number"));
  }
  return out;
}

template <>
std::vector<std::string> convert<std::vector<std::string>>(const XmlRpcValue& v, const std::string& name,
                                                           std::size_t size)
{
  const std::string expected = listOf("strings", size);
  checkList(v, name, expected, size);
  std::vector<std::string> out;
  for (int k = 0; k < v.size(); ++k)
  {
    if (v[k].getType() != XmlRpcValue::TypeString)
      throw std::invalid_argument("parameter " + name + ": expected " + expected + ", found " + describe(v[k]) +
                                  " at index " + std::to_string(k));
    out.push_back(static_cast<const std::string&>(v[k]));
  }
  return out;
}

template <>
std::vector<std::vector<double>> convert<std::vector<std::vector<double>>>(const XmlRpcValue& v,
                                                                           const std::string& name, std::size_t size)
{
  const std::string expected =
      size > 0 ? "a list of lists of " + std::to_string(size) + " numbers" : "a list of lists of numbers";
  checkList(v, name, expected, 0);
  std::vector<std::vector<double>> out;
  for (int k = 0; k < v.size(); ++k)
    out.push_back(convert<std::vector<double>>(v[k], name + "[" + std::to_string(k) + "]", size));
  return out;
}

template <typename T>
void readParam(const ros::NodeHandle& private_nh, const std::string& name, T& value, std::size_t expected_size)
{
  XmlRpcValue raw;
  if (!private_nh.getParam(name, raw))
    return;  // not set: the default stays
  value = convert<T>(raw, private_nh.resolveName(name), expected_size);
}

template void readParam<double>(const ros::NodeHandle&, const std::string&, double&, std::size_t);
template void readParam<int>(const ros::NodeHandle&, const std::string&, int&, std::size_t);
template void readParam<bool>(const ros::NodeHandle&, const std::string&, bool&, std::size_t);
template void readParam<std::string>(const ros::NodeHandle&, const std::string&, std::string&, std::size_t);
template void readParam<std::vector<double>>(const ros::NodeHandle&, const std::string&, std::vector<double>&,
                                             std::size_t);
template void readParam<std::vector<std::string>>(const ros::NodeHandle&, const std::string&, std::vector<std::string>&,
                                                  std::size_t);
template void readParam<std::vector<std::vector<double>>>(const ros::NodeHandle&, const std::string&,
                                                          std::vector<std::vector<double>>&, std::size_t);

std::vector<std::string> unknownParams(const std::vector<std::string>& server_names, const std::string& ns,
                                       const std::vector<std::string>& known)
{
  std::string prefix = ns;
  if (prefix.empty() || prefix.back() != '/')
    prefix += '/';
  // `name` is `k` or lies below it ("TWPS/weight" below "TWPS").
  auto covers = [](const std::string& k, const std::string& name) {
    return name.compare(0, k.size(), k) == 0 && (name.size() == k.size() || name[k.size()] == '/');
  };
  std::vector<std::string> unknown;
  for (const std::string& n : server_names)
  {
    if (n.size() <= prefix.size() || n.compare(0, prefix.size(), prefix) != 0)
      continue;
    const std::string rel = n.substr(prefix.size());
    if (std::any_of(known.begin(), known.end(), [&](const std::string& k) { return covers(k, rel); }))
      continue;
    // In a namespace of known names ("sensor_model/hti" beside "sensor_model/hit") the whole name is at fault;
    // elsewhere its first component (the rest lies below it).
    const std::string first = rel.substr(0, rel.find('/'));
    const bool known_namespace = std::any_of(
        known.begin(), known.end(), [&](const std::string& k) { return k.size() > first.size() && covers(first, k); });
    unknown.push_back(prefix + (known_namespace ? rel : first));
  }
  std::sort(unknown.begin(), unknown.end());
  unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
  return unknown;
}

std::vector<std::string> warnUnknownParams(const ros::NodeHandle& private_nh, const std::vector<std::string>& known)
{
  std::vector<std::string> names;
  if (!private_nh.getParamNames(names))
    return {};
  const std::vector<std::string> unknown = unknownParams(names, private_nh.getNamespace(), known);
  for (const std::string& n : unknown)
    ROS_WARN_STREAM("unknown parameter " << n << " is ignored (misspelt?)");
  return unknown;
}

}  // namespace params
}  // namespace online_coverage
