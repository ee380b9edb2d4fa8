// rviz loads rviz/coverage.rviz with online_coverage/CoveragePanel under Xvfb on a 1280x720 screen (private
// roscore, a fake /coverage/status publisher, no coverage nodelet) and runs cleanly: alive after 12 s, no
// errors in its log, the panel reports its topic and the first status, its Apply button and every row of
// its legend lie fully inside the window (no scrolling) and the window fits the screen, and the screen is
// not blank. The config shows the tiles and
// the regions as one OccupancyGrid each (rviz Map displays), not as markers.
#include <gtest/gtest.h>

#include <stb/stb_image.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
bool onPath(const std::string& program)
{
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

std::string readFile(const std::filesystem::path& p)
{
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

std::string lower(std::string s)
{
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The log lines that rviz prints under Xvfb here and that are harmless (docs: ros-setup.md).
bool harmless(const std::string& line)
{
  return contains(line, "media_export") || contains(line, "Forcing OpenGl version 0.") ||
         contains(line, "active samplers with a different type");
}
}  // namespace

// The config draws the tiles and the region tints as one nav_msgs/OccupancyGrid each (a texture in rviz, one
// message per tick whatever the number of tiles), with a frame rate of at least 20 fps.
TEST(RvizConfig, TilesAndRegionsAreMapDisplays)
{
  const std::string cfg = readFile(RVIZ_CONFIG);
  ASSERT_FALSE(cfg.empty()) << RVIZ_CONFIG;
  auto display = [&](const std::string& topic) {
    // The display block that names this topic: from the "- " before it to the topic line.
    const auto at = cfg.find("Topic: " + topic + "\n");
    if (at == std::string::npos)
      return std::string();
    const auto begin = cfg.rfind("    - ", at);
    return cfg.substr(begin, at - begin);
  };
  const std::string tiles = display("/coverage/tiles");
  EXPECT_TRUE(contains(tiles, "Class: rviz/Map")) << tiles;
  EXPECT_TRUE(contains(tiles, "Color Scheme: map")) << tiles;
  const std::string regions = display("/coverage/regions");
  EXPECT_TRUE(contains(regions, "Class: rviz/Map")) << regions;
  EXPECT_TRUE(contains(regions, "Color Scheme: costmap")) << regions;
  EXPECT_TRUE(contains(cfg, "Frame Rate: 30")) << "rviz's frame rate is capped below 30 fps";
  EXPECT_TRUE(contains(cfg, "Width: 1280")) << "the window is not 1280 wide";
  EXPECT_TRUE(contains(cfg, "Height: 720")) << "the window is not 720 high";
}

TEST(RvizPanel, LoadsUnderXvfb)
{
  for (const char* program : { "xvfb-run", "rviz", "roscore", "rostopic", "import" })
    if (!onPath(program))
      GTEST_SKIP() << program << " is not installed (apt-get install xvfb xauth rviz imagemagick)";

  const auto out = std::filesystem::temp_directory_path() / ("test_rviz_panel_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  // The fake publisher (rostopic) needs the generated Python messages: in a fresh workspace catkin's cached
  // test environment sets PYTHONPATH from before they existed.
  const char* pythonpath = std::getenv("PYTHONPATH");
  const std::string cmd = std::string("PYTHONPATH='") + DEVEL_PYTHONPATH +
                          (pythonpath ? std::string(":") + pythonpath : "") + "' bash '" + RUN_RVIZ_SCRIPT + "' '" +
                          RVIZ_CONFIG + "' '" + out.string() + "' 12 >'" + (out / "run.log").string() + "' 2>&1";
  std::filesystem::create_directories(out);
  const int rc = std::system(cmd.c_str());
  const std::string run_log = readFile(out / "run.log");
  ASSERT_EQ(rc, 0) << run_log;

  const std::string log = readFile(out / "rviz.log");
  SCOPED_TRACE("rviz log:\n" + log);
  ASSERT_FALSE(log.empty()) << "rviz wrote nothing; " << run_log;
  EXPECT_TRUE(std::filesystem::exists(out / "alive")) << "rviz was not running after 12 s";
  // rviz's own startup lines: it really started and created its render window.
  EXPECT_TRUE(contains(log, "rviz version")) << "no rviz startup line";
  EXPECT_TRUE(contains(log, "OpenGl version")) << "rviz did not create its OpenGL context";
  // The panel was created from the config and subscribed to the configured topic ...
  EXPECT_TRUE(contains(log, "CoveragePanel: status from /coverage/status, services /coverage/configure"))
      << "online_coverage/CoveragePanel was not created";
  // ... and received the fake status.
  EXPECT_TRUE(contains(log, "CoveragePanel: first status on /coverage/status: exploring, 42 tiles covered"))
      << "the panel did not receive /coverage/status; fake publisher: " << readFile(out / "pub.log");

  // The panel's own report of its layout, 2 s after it was shown (CoveragePanel::reportLayout).
  EXPECT_TRUE(contains(log, "CoveragePanel: Apply button")) << "the panel did not report its layout";
  EXPECT_TRUE(contains(log, "fully visible")) << "the Apply button is cut off at 1280x720";
  EXPECT_TRUE(contains(log, "window fits the screen")) << "rviz's window is larger than 1280x720";
  // Every row of the legend (its tab shown for the check): the five tile states, the region tint and the six
  // markers, none cut off by the dock or the window (it used to need scrolling for unreachable and critical).
  EXPECT_TRUE(contains(log, "CoveragePanel: legend: all 12 rows fully visible"))
      << "legend rows are cut off at 1280x720, or the panel did not report them";
  EXPECT_FALSE(contains(log, "rows cut off")) << "legend rows are cut off at 1280x720";

  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line))
  {
    if (harmless(line))
      continue;
    EXPECT_FALSE(contains(line, "ERROR")) << line;
    EXPECT_FALSE(contains(line, "Failed to load")) << line;
    EXPECT_FALSE(contains(line, "PluginlibFactory: The plugin for class")) << line;
    if (contains(line, "CoveragePanel"))
    {
      const std::string l = lower(line);
      EXPECT_FALSE(contains(l, "fail") || contains(l, "error") || contains(l, "cannot")) << line;
    }
  }

  // The screenshot decodes and is not one flat colour (rviz drew its window and the panel).
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((out / "shot.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr) << "no screenshot: " << run_log;
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  std::set<unsigned> colours;
  for (int i = 0; i < w * h && colours.size() < 64; i += 97)
    colours.insert((unsigned{ px[3 * i] } << 16) | (unsigned{ px[3 * i + 1] } << 8) | px[3 * i + 2]);
  stbi_image_free(px);
  EXPECT_GE(colours.size(), 16u) << "the screen is (nearly) one flat colour";

  if (!HasFailure())
    std::filesystem::remove_all(out);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
