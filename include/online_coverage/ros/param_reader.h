// Typed reading of private ROS parameters: a wrongly typed parameter is an error naming it, an unknown one
// a warning. The type logic works on XmlRpc::XmlRpcValue and needs no master (test/test_param_reader.cpp).
#pragma once

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace online_coverage
{
namespace params
{
/// What a parameter value is, for messages: "the string 'abc'", "the integer 0", "a list of 3 values", ...
std::string describe(const XmlRpc::XmlRpcValue& value);

/**
 * A parameter value as T: double (an integer is accepted too; NaN is not), int, bool, std::string,
 * std::vector<double> (a list of numbers), std::vector<std::string>, std::vector<std::vector<double>> (a list of
 * lists of numbers, e.g. a polygon [[x, y], ...]; expected_size then applies to each inner list). No other conversion
 * is made: a string where a number is expected, a number where a list is expected (`grid_size:=0`), a double where an
 * int is expected are errors. `expected_size` > 0 also requires a list of that length.
 * @throws std::invalid_argument "parameter NAME: expected <type>, found <describe(value)>"
 */
template <typename T>
T convert(const XmlRpc::XmlRpcValue& value, const std::string& name, std::size_t expected_size = 0);

/**
 * Reads the private parameter `name` into `value`, which keeps its (default) value when the parameter is not
 * set: a drop-in for `pnh.param(name, value, value)` that refuses wrong types instead of silently using the
 * default. @throws std::invalid_argument naming the parameter's resolved name, the type expected and what it holds
 */
template <typename T>
void readParam(const ros::NodeHandle& private_nh, const std::string& name, T& value, std::size_t expected_size = 0);

/// The same, returning the value (or `fallback` when the parameter is not set).
template <typename T>
T readParam(const ros::NodeHandle& private_nh, const std::string& name, const T& fallback,
            std::size_t expected_size = 0)
{
  T value = fallback;
  readParam(private_nh, name, value, expected_size);
  return value;
}

/**
 * The parameters under namespace `ns` (e.g. "/coverage") among `server_names` (all names on the parameter
 * server) that are none of `known` and lie below none of them: e.g. "/coverage/robt_radius". A known name
 * also covers everything below it ("TWPS" covers "/coverage/TWPS/weight"); a known name may be nested
 * ("sensor_model/hit"). An unknown name is given by its first component below `ns` ("/coverage/gird/x" as
 * "/coverage/gird"), or whole when that component is a namespace of known names ("/coverage/sensor_model/hti").
 * Sorted, each once.
 */
std::vector<std::string> unknownParams(const std::vector<std::string>& server_names, const std::string& ns,
                                       const std::vector<std::string>& known);

/// unknownParams of private_nh's namespace on the running master; logs one ROS_WARN per unknown parameter,
/// naming it, and returns them (empty when the master cannot be asked).
std::vector<std::string> warnUnknownParams(const ros::NodeHandle& private_nh, const std::vector<std::string>& known);

}  // namespace params
}  // namespace online_coverage
