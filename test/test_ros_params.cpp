// The parameters are written once, in the params structs: config/coverage.yaml, config/simulated_robot.yaml and
// the README's table of the coverage nodelet's parameters must name the same parameters with the same defaults.
// No master: the structs' forEach() gives the names and the defaults.
#include <online_coverage/ros/coverage_ros.h>
#include <online_coverage/ros/simulated_robot.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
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

/// The node at a parameter name, "a/b" in the map under key "a" (as rosparam loads it); undefined when missing.
YAML::Node lookup(const YAML::Node& root, const std::string& name)
{
  const std::size_t slash = name.find('/');
  if (slash == std::string::npos)
    return root[name];
  const YAML::Node child = root[name.substr(0, slash)];
  if (!child || !child.IsMap())
    return YAML::Node(YAML::NodeType::Undefined);
  return lookup(child, name.substr(slash + 1));
}

/// Checks a YAML file of parameters against a params struct: every field is a key with the field's default,
/// or (when `commented` allows it) a commented-out "# name:" line for a field without a default; no other keys.
template <class Params>
void checkYaml(const std::string& path, const std::set<std::string>& commented)
{
  const std::string text = readFile(path);
  ASSERT_FALSE(text.empty()) << path;
  const YAML::Node yaml = YAML::Load(text);
  std::set<std::string> seen, namespaces;
  Params().forEach([&](const char* name, const auto& value) {
    seen.insert(name);
    const std::string n = name;
    if (n.find('/') != std::string::npos)
      namespaces.insert(n.substr(0, n.find('/')));
    if (!lookup(yaml, name))
    {
      const bool is_commented = std::regex_search(text, std::regex(std::string("(^|\n)# ") + name + ":"));
      EXPECT_TRUE(commented.count(name) && is_commented) << path << " lacks the parameter " << name;
      return;
    }
    const std::string d = differs(lookup(yaml, name), value);
    EXPECT_EQ(d, "") << path << ": " << name << " " << d << ", the default is " << show(value);
  });
  for (const auto& kv : yaml)
  {
    const std::string key = kv.first.as<std::string>();
    if (namespaces.count(key) && kv.second.IsMap())
    {
      for (const auto& child : kv.second)
        EXPECT_TRUE(seen.count(key + "/" + child.first.as<std::string>()))
            << path << " has " << key << "/" << child.first.as<std::string>()
            << ", which is no parameter of the struct";
      continue;
    }
    EXPECT_TRUE(seen.count(key)) << path << " has " << key << ", which is no parameter of the struct";
  }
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
    const std::regex name_re("`~([\\w/]+)`");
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

TEST(RosParams, TheSimulatedLasersMountIsWithinAMetreOfTheRobotsCentre)
{
  oc::SimulatedRobotParams p;
  p.map = "world.yaml";
  p.mount_x = 0.08;
  p.mount_y = -0.03;
  EXPECT_NO_THROW(p.validate());
  const auto message = [&]() -> std::string {
    try
    {
      p.validate();
    }
    catch (const std::invalid_argument& e)
    {
      return e.what();
    }
    return "";
  };
  p.mount_x = 2.0;
  EXPECT_NE(message().find("~mount_x = 2"), std::string::npos) << message();
  p.mount_x = 0.8;
  p.mount_y = 0.8;  // each within 1 m, together 1.13 m away
  EXPECT_NE(message().find("within 1 m"), std::string::npos) << message();
  p.mount_y = std::nan("");
  EXPECT_NE(message().find("~mount_y = nan"), std::string::npos) << message();
}

TEST(RosParams, NamesAreTheFieldsOnce)
{
  for (const auto& names : { oc::CoverageRosParams::names(), oc::SimulatedRobotParams::names() })
  {
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    EXPECT_GT(names.size(), 20u);
  }
  const auto names = oc::CoverageRosParams::names();
  for (const char* n : { "robot_radius", "coverage_polygon", "max_redirects", "max_vanished", "tf_cache",
                         "sensor_model/hit", "sensor_model/miss", "sensor_model/min", "sensor_model/max",
                         "sensor_model/occupancy_threshold", "hit_offset", "noise_offset" })
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

namespace
{
/// validate()'s message, or "" when the parameters are valid.
std::string validationError(const oc::CoverageRosParams& p)
{
  try
  {
    p.validate();
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}

/// Starts with the parameter's name and value ("parameter ~sensor_model/hit = 0.500000: ...").
::testing::AssertionResult namesParam(const std::string& error, const std::string& name, const std::string& value)
{
  const std::string head = "parameter ~" + name + " = " + value + ": ";
  if (error.rfind(head, 0) == 0)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected an error starting with '" << head << "', got '" << error << "'";
}
}  // namespace

TEST(RosParams, SensorModelDefaultsAreTheMappingsDefaults)
{
  // Nothing changes for a user who sets none of them: the OnlineMapConfig the nodelet builds is the default one.
  const oc::CoverageRosParams p;
  EXPECT_EQ(validationError(p), "");
  const oc::mapping::OnlineMapConfig d;
  const oc::mapping::OnlineMapConfig m = p.mapperConfig(10, 10, Eigen::Vector2d::Zero(), std::nullopt).map;
  EXPECT_EQ(m.prob_hit, d.prob_hit);
  EXPECT_EQ(m.prob_miss, d.prob_miss);
  EXPECT_EQ(m.occupancy_thres, d.occupancy_thres);
  EXPECT_EQ(m.clamp_min, d.clamp_min);
  EXPECT_EQ(m.clamp_max, d.clamp_max);
  EXPECT_EQ(m.hit_offset, d.hit_offset);
  EXPECT_EQ(m.noise_offset, d.noise_offset);
  EXPECT_EQ(p.noise_offset, 2.0);
  EXPECT_EQ(p.sensor_hit, 0.7);  // OctoMap's values, as octomap_server's (which rounds the bounds to 0.12, 0.97)
  EXPECT_EQ(p.sensor_min, 0.1192);
  EXPECT_EQ(p.hit_offset, 0.0);
}

TEST(RosParams, BadSensorModelValuesNameTheParameterAndValue)
{
  struct Case
  {
    const char* name;
    std::function<void(oc::CoverageRosParams&)> set;
    const char* value;
  };
  const std::vector<Case> cases{
    { "sensor_model/hit", [](auto& p) { p.sensor_hit = 0.5; }, "0.500000" },
    { "sensor_model/hit", [](auto& p) { p.sensor_hit = 1.0; }, "1.000000" },
    { "sensor_model/hit", [](auto& p) { p.sensor_hit = std::nan(""); }, "nan" },
    { "sensor_model/miss", [](auto& p) { p.sensor_miss = 0.0; }, "0.000000" },
    { "sensor_model/miss", [](auto& p) { p.sensor_miss = 0.5; }, "0.500000" },
    { "sensor_model/occupancy_threshold", [](auto& p) { p.occupancy_threshold = 1.0; }, "1.000000" },
    { "sensor_model/occupancy_threshold", [](auto& p) { p.occupancy_threshold = 0.0; }, "0.000000" },
    { "sensor_model/min", [](auto& p) { p.sensor_min = 0.0; }, "0.000000" },
    { "sensor_model/min", [](auto& p) { p.sensor_min = 0.5; }, "0.500000" },  // = the threshold
    { "sensor_model/min", [](auto& p) { p.occupancy_threshold = 0.1; }, "0.119200" },
    { "sensor_model/max", [](auto& p) { p.sensor_max = 0.5; }, "0.500000" },
    { "sensor_model/max", [](auto& p) { p.sensor_max = 1.0; }, "1.000000" },
    { "sensor_model/max", [](auto& p) { p.occupancy_threshold = 0.98; }, "0.971000" },
    { "hit_offset", [](auto& p) { p.hit_offset = -0.01; }, "-0.010000" },
    { "hit_offset", [](auto& p) { p.hit_offset = 1.5; }, "1.500000" },
    { "hit_offset", [](auto& p) { p.hit_offset = std::nan(""); }, "nan" },
    { "noise_offset", [](auto& p) { p.noise_offset = -1.0; }, "-1.000000" },
    { "noise_offset", [](auto& p) { p.noise_offset = 12.0; }, "12.000000" },
    { "noise_offset", [](auto& p) { p.noise_offset = std::nan(""); }, "nan" },
    { "confirm_scans", [](auto& p) { p.confirm_scans = -1; }, "-1" },
    { "confirm_scans", [](auto& p) { p.confirm_scans = 256; }, "256" },
    { "reopen_probability", [](auto& p) { p.reopen_probability = 0.5; }, "0.500000" },
    // Below a lowered threshold (0.45 was fine with the default one).
    { "reopen_probability",
      [](auto& p) {
        p.occupancy_threshold = 0.4;
        p.reopen_probability = 0.45;
      },
      "0.450000" },
    // With ~clear_obstacles, below the lower clamping bound: no voxel ever gets there.
    { "reopen_probability",
      [](auto& p) {
        p.clear_obstacles = true;
        p.sensor_min = 0.3;
      },
      "0.200000" },
  };
  for (const Case& c : cases)
  {
    oc::CoverageRosParams p;
    c.set(p);
    const std::string error = validationError(p);
    EXPECT_TRUE(namesParam(error, c.name, c.value)) << c.name << " = " << c.value;
  }
  // The threshold is named in the errors that depend on it.
  oc::CoverageRosParams p;
  p.occupancy_threshold = 0.4;
  p.reopen_probability = 0.45;
  EXPECT_NE(validationError(p).find("~sensor_model/occupancy_threshold (0.400000)"), std::string::npos)
      << validationError(p);
}

TEST(RosParams, NonDefaultSensorModelsThatHoldTogetherAreAccepted)
{
  oc::CoverageRosParams p;
  p.sensor_min = 0.3;  // above ~reopen_probability, but ~clear_obstacles and ~confirm_scans are off
  p.confirm_scans = 0;
  EXPECT_EQ(validationError(p), "");
  p.confirm_scans = 5;  // stray hits could then never heal
  EXPECT_TRUE(namesParam(validationError(p), "reopen_probability", "0.200000")) << validationError(p);
  p = oc::CoverageRosParams();
  p.occupancy_threshold = 0.6;  // a raised threshold leaves room for a higher re-open probability
  p.reopen_probability = 0.55;
  p.clear_obstacles = true;
  EXPECT_EQ(validationError(p), "");
  // Every set the nodelet accepts, the mapping accepts too (validate() leaves none to throw later).
  EXPECT_NO_THROW(oc::mapping::ScanMapper(10, 10, Eigen::Vector2d::Zero(), 0.2,
                                          p.mapperConfig(10, 10, Eigen::Vector2d::Zero(), std::nullopt)));
  p.hit_offset = 1.0;
  p.sensor_hit = 0.99;
  p.sensor_miss = 0.01;
  EXPECT_EQ(validationError(p), "");
  EXPECT_NO_THROW(oc::mapping::ScanMapper(10, 10, Eigen::Vector2d::Zero(), 0.2,
                                          p.mapperConfig(10, 10, Eigen::Vector2d::Zero(), std::nullopt)));
}

TEST(RosParams, SensorModelReachesTheOctoMap)
{
  oc::CoverageRosParams p;
  p.sensor_hit = 0.62;
  p.sensor_miss = 0.45;
  p.sensor_min = 0.05;
  p.sensor_max = 0.99;
  p.occupancy_threshold = 0.55;
  p.hit_offset = 0.025;
  p.noise_offset = 1.5;
  p.max_range = 5.0;
  p.confirm_scans = 7;
  p.grid_size = { 2.0, 2.0 };
  ASSERT_EQ(validationError(p), "");
  const oc::mapping::ScanMapperConfig config = p.mapperConfig(10, 10, Eigen::Vector2d::Zero(), std::nullopt);
  EXPECT_EQ(config.confirm_scans, 7);
  EXPECT_EQ(config.map.resolution, 0.05);  // automatic: 0.2 m tiles
  EXPECT_EQ(config.map.max_range, 5.0);
  ASSERT_TRUE(config.map.extent.has_value());  // a fixed grid: the grid plus one tile
  EXPECT_TRUE(config.map.extent->min().isApprox(Eigen::Vector2d(-0.2, -0.2)));
  EXPECT_TRUE(config.map.extent->max().isApprox(Eigen::Vector2d(2.2, 2.2)));
  // The mapper made from it (as CoverageRos::resetState makes it) has the OcTree with that sensor model.
  const oc::mapping::ScanMapper mapper(10, 10, Eigen::Vector2d::Zero(), 0.2, config);
  const octomap::OcTree& tree = mapper.map().tree();
  EXPECT_NEAR(tree.getProbHit(), 0.62, 1e-6);
  EXPECT_NEAR(tree.getProbMiss(), 0.45, 1e-6);
  EXPECT_NEAR(tree.getClampingThresMin(), 0.05, 1e-6);
  EXPECT_NEAR(tree.getClampingThresMax(), 0.99, 1e-6);
  EXPECT_NEAR(tree.getOccupancyThres(), 0.55, 1e-6);
  EXPECT_EQ(mapper.map().config().hit_offset, 0.025);
  EXPECT_EQ(mapper.map().config().noise_offset, 1.5);

  // ~hit_offset moves the occupied voxel: a wall measured at 0.98 m marks the voxel [0.95, 1.0) without it and
  // [1.0, 1.05) with 0.025 m, leaving [0.95, 1.0) free.
  oc::mapping::LaserScan scan;
  scan.pose = { 0.0, 0.025, 0.0 };  // the beam runs along voxel centres (y 0.025, z 0.175)
  scan.mount_height = 0.175;
  scan.angles = { 0.0 };
  scan.ranges = { 0.98 };
  for (const double offset : { 0.0, 0.025 })
  {
    p.hit_offset = offset;
    oc::mapping::OnlineMap map(p.mapperConfig(10, 10, Eigen::Vector2d::Zero(), std::nullopt).map);
    map.insertScan(scan);
    const octomap::OcTreeNode* in_front = map.tree().search(0.975, 0.025, 0.175);
    const octomap::OcTreeNode* behind = map.tree().search(1.025, 0.025, 0.175);
    ASSERT_NE(in_front, nullptr) << offset;
    EXPECT_EQ(map.tree().isNodeOccupied(in_front), offset == 0.0) << offset;
    if (offset > 0.0)
    {
      ASSERT_NE(behind, nullptr);
      EXPECT_TRUE(map.tree().isNodeOccupied(behind));
    }
    else
      EXPECT_EQ(behind, nullptr);
  }
}

TEST(RosParams, AutomaticVoxelSizeReportsAMisalignedOrigin)
{
  oc::CoverageRosParams p;
  bool aligned = false;
  EXPECT_EQ(p.mapperConfig(10, 10, Eigen::Vector2d(0.4, -0.2), std::nullopt, &aligned).map.resolution, 0.05);
  EXPECT_TRUE(aligned);
  EXPECT_FALSE(p.mapperConfig(10, 10, Eigen::Vector2d(0.4, -0.2), std::nullopt).map.extent.has_value());  // growing
  p.octomap_resolution = 0.04;  // set: taken as it is, nothing to report
  EXPECT_EQ(p.mapperConfig(10, 10, Eigen::Vector2d(0.013, 0.0), std::nullopt, &aligned).map.resolution, 0.04);
  EXPECT_TRUE(aligned);
  p.octomap_resolution = 0.0;
  p.mapperConfig(10, 10, Eigen::Vector2d(0.013, 0.0), std::nullopt, &aligned);
  EXPECT_FALSE(aligned);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
