// The parameters are written once, in the params structs: config/coverage.yaml, config/simulated_robot.yaml and
// the README's table of the coverage nodelet's parameters must name the same parameters with the same defaults.
// No master: the structs' forEach() gives the names and the defaults.
#include <online_coverage/ros/coverage_ros.h>
#include <online_coverage/ros/simulated_robot.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace oc = online_coverage;

namespace
{
std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Empty when `node` holds `value` (numbers within 1e-9, lists element by element), else what differs.
template <class T>
std::string differs(const YAML::Node& node, const T& value)
{
  try
  {
    if constexpr (std::is_same_v<T, double>)
    {
      const double v = node.as<double>();
      return std::abs(v - value) <= 1e-9 * std::max(1.0, std::abs(value)) ? "" : "holds " + node.as<std::string>();
    }
    else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, int> || std::is_same_v<T, bool>)
    {
      if (node.IsNull())  // `key:` or `key: ""` read as null by some writers
        return std::is_same_v<T, std::string> && value == T{} ? "" : "is empty";
      return node.as<T>() == value ? "" : "holds '" + node.as<std::string>() + "'";
    }
    else
    {
      return node.as<T>() == value ? "" : "holds a different list";
    }
  }
  catch (const YAML::Exception& e)
  {
    return std::string("does not read as the field's type: ") + e.what();
  }
}

template <class T>
std::string show(const T& v)
{
  std::ostringstream s;
  if constexpr (std::is_same_v<T, std::string>)
    s << "'" << v << "'";
  else if constexpr (std::is_arithmetic_v<T>)
    s << v;
  else
    s << "a list of " << v.size();
  return s.str();
}

/// Checks a YAML file of parameters against a params struct: every field is a key with the field's default,
/// or (when `commented` allows it) a commented-out "# name:" line for a field without a default; no other keys.
template <class Params>
void checkYaml(const std::string& path, const std::set<std::string>& commented)
{
  const std::string text = readFile(path);
  ASSERT_FALSE(text.empty()) << path;
  const YAML::Node yaml = YAML::Load(text);
  std::set<std::string> seen;
  Params().forEach([&](const char* name, const auto& value) {
    seen.insert(name);
    if (!yaml[name])
    {
      const bool is_commented = std::regex_search(text, std::regex(std::string("(^|\n)# ") + name + ":"));
      EXPECT_TRUE(commented.count(name) && is_commented) << path << " lacks the parameter " << name;
      return;
    }
    const std::string d = differs(yaml[name], value);
    EXPECT_EQ(d, "") << path << ": " << name << " " << d << ", the default is " << show(value);
  });
  for (const auto& kv : yaml)
    EXPECT_TRUE(seen.count(kv.first.as<std::string>()))
        << path << " has " << kv.first.as<std::string>() << ", which is no parameter of the struct";
}

/// The README's table under "### Parameters" of the coverage nodelet: name -> the default as written.
std::map<std::string, std::string> readmeTable(const std::string& path)
{
  std::istringstream in(readFile(path));
  std::map<std::string, std::string> out;
  std::string line;
  bool in_section = false, in_nodelet = false;
  while (std::getline(in, line))
  {
    if (line.rfind("## ", 0) == 0)
      in_nodelet = line == "## online_coverage/CoverageNodelet";
    if (line.rfind("### ", 0) == 0)
      in_section = in_nodelet && line == "### Parameters";
    if (!in_section || line.rfind("| `~", 0) != 0)
      continue;
    // | names | type | default | meaning |
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');)
      cells.push_back(cell);
    if (cells.size() < 3)
      continue;
    std::vector<std::string> names;
    const std::regex name_re("`~(\\w+)`");
    for (std::sregex_iterator it(cells[0].begin(), cells[0].end(), name_re), end; it != end; ++it)
      names.push_back((*it)[1]);
    // The default: backticks dropped, a remark in parentheses cut off, one value per name ("0.0, 0.5").
    std::string d = std::regex_replace(cells[2], std::regex("`"), "");
    d = std::regex_replace(d, std::regex(" \\(.*\\)"), "");
    d = std::regex_replace(d, std::regex("^\\s+|\\s+$"), "");
    std::vector<std::string> values;
    if (names.size() > 1)
    {
      std::stringstream vs(d);
      for (std::string v; std::getline(vs, v, ',');)
        values.push_back(std::regex_replace(v, std::regex("^\\s+|\\s+$"), ""));
    }
    else
      values.push_back(d);
    for (std::size_t k = 0; k < names.size(); ++k)
      out[names[k]] = k < values.size() ? values[k] : "";
  }
  return out;
}
}  // namespace

TEST(RosParams, CoverageYamlHoldsEveryParameterWithItsDefault)
{
  checkYaml<oc::CoverageRosParams>(std::string(SOURCE_DIR) + "/config/coverage.yaml", {});
}

TEST(RosParams, SimulatedRobotYamlHoldsEveryParameterWithItsDefault)
{
  // ~map is required (no default) and ~start defaults to a computed tile: both are documented, commented out.
  checkYaml<oc::SimulatedRobotParams>(std::string(SOURCE_DIR) + "/config/simulated_robot.yaml", { "map", "start" });
}

TEST(RosParams, ReadmeTableHoldsEveryParameterWithItsDefault)
{
  const std::string path = std::string(SOURCE_DIR) + "/README.md";
  const auto table = readmeTable(path);
  ASSERT_GT(table.size(), 10u) << "no parameter table under ## online_coverage/CoverageNodelet, ### Parameters";
  std::set<std::string> seen;
  oc::CoverageRosParams().forEach([&](const char* name, const auto& value) {
    seen.insert(name);
    const auto it = table.find(name);
    if (it == table.end())
    {
      ADD_FAILURE() << path << ": the parameter table lacks ~" << name;
      return;
    }
    const std::string d = differs(YAML::Load(it->second), value);
    EXPECT_EQ(d, "") << path << ": ~" << name << " (default '" << it->second << "') " << d << ", the default is "
                     << show(value);
  });
  for (const auto& [name, d] : table)
    EXPECT_TRUE(seen.count(name)) << path << "'s table has ~" << name << ", which is no parameter";
}

TEST(RosParams, NamesAreTheFieldsOnce)
{
  for (const auto& names : { oc::CoverageRosParams::names(), oc::SimulatedRobotParams::names() })
  {
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    EXPECT_GT(names.size(), 20u);
  }
  const auto names = oc::CoverageRosParams::names();
  for (const char* n : { "robot_radius", "coverage_polygon", "max_redirects", "tf_cache" })
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
