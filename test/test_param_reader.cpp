// The type logic of the ROS parameter reader (online_coverage/ros/param_reader.h), without a master.
#include <online_coverage/ros/param_reader.h>

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace ocp = online_coverage::params;
using XmlRpc::XmlRpcValue;

namespace
{
template <typename T>
std::string errorOf(const XmlRpcValue& v, std::size_t size = 0)
{
  try
  {
    ocp::convert<T>(v, "/coverage/p", size);
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "NO EXCEPTION";
}

XmlRpcValue list(const std::vector<XmlRpcValue>& values)
{
  XmlRpcValue v;
  v.setSize(static_cast<int>(values.size()));
  for (std::size_t k = 0; k < values.size(); ++k)
    v[static_cast<int>(k)] = values[k];
  return v;
}

TEST(ParamReader, DoublesAcceptIntegersAndNothingElse)
{
  EXPECT_DOUBLE_EQ(ocp::convert<double>(XmlRpcValue(0.25), "x"), 0.25);
  EXPECT_DOUBLE_EQ(ocp::convert<double>(XmlRpcValue(3), "x"), 3.0);
  EXPECT_EQ(errorOf<double>(XmlRpcValue(std::string("abc"))),
            "parameter /coverage/p: expected a number, found the string 'abc'");
  EXPECT_EQ(errorOf<double>(XmlRpcValue(true)), "parameter /coverage/p: expected a number, found the boolean true");
  EXPECT_EQ(errorOf<double>(XmlRpcValue(std::numeric_limits<double>::quiet_NaN())),
            "parameter /coverage/p: expected a number, found the double nan");
  EXPECT_EQ(errorOf<double>(list({ XmlRpcValue(1), XmlRpcValue(2) })),
            "parameter /coverage/p: expected a number, found a list of 2 values");
}

TEST(ParamReader, IntegersBooleansAndStringsAreStrict)
{
  EXPECT_EQ(ocp::convert<int>(XmlRpcValue(360), "x"), 360);
  EXPECT_EQ(errorOf<int>(XmlRpcValue(360.5)), "parameter /coverage/p: expected an integer, found the double 360.5");
  EXPECT_TRUE(ocp::convert<bool>(XmlRpcValue(true), "x"));
  EXPECT_EQ(errorOf<bool>(XmlRpcValue(1)),
            "parameter /coverage/p: expected a boolean (true or false), found the integer 1");
  EXPECT_EQ(ocp::convert<std::string>(XmlRpcValue(std::string("eq5")), "x"), "eq5");
  EXPECT_EQ(errorOf<std::string>(XmlRpcValue(5)), "parameter /coverage/p: expected a string, found the integer 5");
}

TEST(ParamReader, AScalarWhereAListIsExpectedIsAnError)
{
  // grid_size:=0 on the roslaunch command line
  EXPECT_EQ(errorOf<std::vector<double>>(XmlRpcValue(0), 2),
            "parameter /coverage/p: expected a list of 2 numbers, found the integer 0");
  EXPECT_EQ(errorOf<std::vector<double>>(list({ XmlRpcValue(1.0) }), 2),
            "parameter /coverage/p: expected a list of 2 numbers, found a list of 1 value");
  EXPECT_EQ(errorOf<std::vector<double>>(list({ XmlRpcValue(1.0), XmlRpcValue(std::string("a")) }), 2),
            "parameter /coverage/p: expected a list of 2 numbers, found the string 'a' at index 1");
  EXPECT_EQ(ocp::convert<std::vector<double>>(list({ XmlRpcValue(15), XmlRpcValue(7.5) }), "x", 2),
            (std::vector<double>{ 15.0, 7.5 }));
  EXPECT_EQ(ocp::convert<std::vector<double>>(list({}), "x").size(), 0u);  // any length without a size
  EXPECT_EQ(ocp::convert<std::vector<std::string>>(list({ XmlRpcValue(std::string("a")) }), "x"),
            (std::vector<std::string>{ "a" }));
  EXPECT_EQ(errorOf<std::vector<std::string>>(list({ XmlRpcValue(2) })),
            "parameter /coverage/p: expected a list of strings, found the integer 2 at index 0");
}

TEST(ParamReader, ListsOfListsSuchAsAPolygon)
{
  using Polygon = std::vector<std::vector<double>>;
  const XmlRpcValue square =
      list({ list({ XmlRpcValue(0), XmlRpcValue(0) }), list({ XmlRpcValue(2.5), XmlRpcValue(0) }),
             list({ XmlRpcValue(2.5), XmlRpcValue(1) }) });
  EXPECT_EQ(ocp::convert<Polygon>(square, "x", 2), (Polygon{ { 0, 0 }, { 2.5, 0 }, { 2.5, 1 } }));
  EXPECT_EQ(ocp::convert<Polygon>(list({}), "x", 2).size(), 0u);
  // A flat list, a vertex of 3 numbers, a string vertex: one error naming the vertex.
  EXPECT_EQ(errorOf<Polygon>(list({ XmlRpcValue(0), XmlRpcValue(0) }), 2),
            "parameter /coverage/p[0]: expected a list of 2 numbers, found the integer 0");
  EXPECT_EQ(errorOf<Polygon>(list({ list({ XmlRpcValue(0), XmlRpcValue(0), XmlRpcValue(1) }) }), 2),
            "parameter /coverage/p[0]: expected a list of 2 numbers, found a list of 3 values");
  EXPECT_EQ(errorOf<Polygon>(XmlRpcValue(std::string("[[0, 0]]")), 2),
            "parameter /coverage/p: expected a list of lists of 2 numbers, found the string '[[0, 0]]'");
}

TEST(ParamReader, NamespacesAndLongStringsAreDescribed)
{
  XmlRpcValue ns;
  ns["a"] = 1;
  ns["b"] = 2;
  EXPECT_EQ(ocp::describe(ns), "a namespace of 2 parameters");
  EXPECT_EQ(ocp::describe(XmlRpcValue(std::string(100, 'x'))), "the string '" + std::string(40, 'x') + "...'");
  EXPECT_EQ(ocp::describe(XmlRpcValue()), "no value");
}

TEST(ParamReader, UnknownParametersOfTheNamespace)
{
  const std::vector<std::string> server{ "/coverage/robot_radius", "/coverage/robt_radius",
                                         "/coverage/TWPS/weight",  "/coverage/TWPS/other",
                                         "/coverage_other/x",      "/simulated_robot/map",
                                         "/coverage/gird_size",    "/coverage" };
  const std::vector<std::string> known{ "robot_radius", "TWPS", "grid_size" };
  EXPECT_EQ(ocp::unknownParams(server, "/coverage", known),
            (std::vector<std::string>{ "/coverage/gird_size", "/coverage/robt_radius" }));
  EXPECT_EQ(ocp::unknownParams(server, "/coverage/", known),
            (std::vector<std::string>{ "/coverage/gird_size", "/coverage/robt_radius" }));
  EXPECT_TRUE(ocp::unknownParams(server, "/simulated_robot", { "map" }).empty());
  EXPECT_EQ(ocp::unknownParams(server, "/simulated_robot", {}), (std::vector<std::string>{ "/simulated_robot/map" }));
}

TEST(ParamReader, UnknownParametersBesideNestedNames)
{
  // octomap_server's names: ~sensor_model/hit is known, a misspelt sibling and octomap_server's own
  // ~sensor_model/max_range (this nodelet's is ~max_range) are named whole; a known nested name covers nothing else.
  const std::vector<std::string> server{ "/coverage/sensor_model/hit",       "/coverage/sensor_model/hti",
                                         "/coverage/sensor_model/max_range", "/coverage/sensor_modelx/hit",
                                         "/coverage/sensor_model/hit_extra", "/coverage/hit_offset",
                                         "/coverage/sensor_model/hit/below" };
  const std::vector<std::string> known{ "sensor_model/hit", "hit_offset" };
  EXPECT_EQ(ocp::unknownParams(server, "/coverage", known),
            (std::vector<std::string>{ "/coverage/sensor_model/hit_extra", "/coverage/sensor_model/hti",
                                       "/coverage/sensor_model/max_range", "/coverage/sensor_modelx" }));
  // The namespace itself set as a value (`sensor_model: 0.7`) is unknown too.
  EXPECT_EQ(ocp::unknownParams({ "/coverage/sensor_model" }, "/coverage", known),
            (std::vector<std::string>{ "/coverage/sensor_model" }));
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
