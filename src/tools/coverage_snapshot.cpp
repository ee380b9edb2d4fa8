// coverage_snapshot: draws a saved coverage run (coverage_bench --json) as a PNG in the style of the paper's
// Fig. 6-8, offscreen with OSMesa: no display, no ROS master.
#include "cli_args.h"

#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/core/stopwatch.h>
#include <online_coverage/render/snapshot.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace oc = online_coverage;
namespace ocr = online_coverage::render;
namespace fs = std::filesystem;

namespace
{
constexpr const char* kUsage = R"(usage: coverage_snapshot --json FILE --out FILE.png [options]
       coverage_snapshot --state PATH --out FILE.png [options]
       coverage_snapshot --generate rooms:COLSxROWS[:SEED] --out FILE.png [--planner NAME] [options]

Draws a coverage run as a PNG, offscreen (OSMesa; no display needed): obstacles dark, each region's
tiles in its own colour with its boustrophedon lanes, S_i and E_i marked and labelled, backtracking
paths in red, a title line with the metrics and a scale bar.

  --json FILE       runs written by coverage_bench --json or the nodelet's ~save (an array or one object);
                    a run that carries its tile states (the nodelet's run.json) is drawn on them, no map needed;
                    a run state (state.json, or its folder) is read as with --state
  --state PATH      a saved run state (a folder with state.json, or the state.json itself, as written by the
                    nodelet's ~save and autosave or coverage_bench --save-state): drawn on its own tile states
  --run K           which run of the array, 0-based (default 0, the first)
  --map FILE        the map_server YAML to draw on, instead of the run's tile states or its "map" (which is
                    used as given, else relative to the JSON's folder; "generated:rooms:..." is regenerated)
  --generate SPEC   no JSON: generate rooms:COLSxROWS[:SEED] and run the coverage first
  --planner NAME    with --generate: the backtracking planner (default TWPS)
  --robot-radius M  with --generate: robot radius [m] (default 0.1)
  --out FILE        the PNG to write (its folder must exist)
  --width PX        image width [px] (default 1200)
  --title TEXT      replaces the title line
  --no-labels       no S_i/E_i labels
  --no-lanes        no lane lines (region tints only)
  --font FILE       TrueType font (default: $ONLINE_COVERAGE_FONT, else DejaVuSans.ttf of fonts-dejavu-core)
  --timing [N]      render N times (default 5) and print the median render and write times on stderr
  -h, --help        this text

Exit status: 0 written; 2 bad input (missing or malformed JSON or state, no such run, map not found or not
matching the run, empty run, unwritable output) or no OSMesa context; one error line on stderr.
)";

struct Options
{
  std::string json;
  std::string state;
  std::size_t run = 0;
  std::string map;
  std::string generate;
  std::string planner = "TWPS";
  double robot_radius = 0.1;
  std::string out;
  ocr::SnapshotOptions snapshot;
  int timing = 0;
};

using oc::cli::fail;

/// A run state's folder, or a file that starts as a run state manifest does.
bool isRunState(const std::string& path)
{
  if (fs::is_directory(path))
    return true;
  std::ifstream f(path);
  std::string head(160, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  return head.find(std::string("\"format\": \"") + oc::kRunStateFormat + "\"") != std::string::npos;
}

Options parse(int argc, char** argv)
{
  Options o;
  for (oc::cli::Args args(argc, argv); args.next();)
  {
    const std::string a = args.flag();
    if (a == "-h" || a == "--help")
    {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    else if (a == "--json")
      o.json = args.value();
    else if (a == "--state")
      o.state = args.value();
    else if (a == "--run")
      o.run = static_cast<std::size_t>(oc::cli::integerIn(a, args.value(), 0, 1000000000));
    else if (a == "--map")
      o.map = args.value();
    else if (a == "--generate")
      o.generate = args.value();
    else if (a == "--planner")
      o.planner = args.value();
    else if (a == "--robot-radius")
    {
      const std::string v = args.value();
      try
      {
        std::size_t used = 0;
        o.robot_radius = std::stod(v, &used);
        if (used != v.size() || !(o.robot_radius > 0.0) || !std::isfinite(o.robot_radius))
          throw std::invalid_argument(v);
      }
      catch (const std::exception&)
      {
        fail("--robot-radius: '" + v + "' is not a positive number of metres");
      }
    }
    else if (a == "--out")
      o.out = args.value();
    else if (a == "--width")
      o.snapshot.width = static_cast<int>(oc::cli::integerIn(a, args.value(), 200, 16000));
    else if (a == "--title")
      o.snapshot.title = args.value();
    else if (a == "--no-labels")
      o.snapshot.show_labels = false;
    else if (a == "--no-lanes")
      o.snapshot.show_lanes = false;
    else if (a == "--font")
      o.snapshot.font_path = args.value();
    else if (a == "--timing")
    {
      o.timing = 5;
      if (args.valueFollows())
        o.timing = static_cast<int>(oc::cli::integerIn(a, args.value(), 1, 1000));
    }
    else
      fail("unknown option '" + a + "' (see --help)");
  }
  if (o.out.empty())
    fail("--out FILE.png is required (see --help)");
  if (!o.json.empty() && isRunState(o.json))
    o.state = std::move(o.json);
  if (int(!o.json.empty()) + int(!o.generate.empty()) + int(!o.state.empty()) != 1)
    fail("give exactly one of --json FILE, --state PATH and --generate SPEC (see --help)");
  if (!o.snapshot.font_path.empty() && !fs::is_regular_file(o.snapshot.font_path))
    fail("--font: " + o.snapshot.font_path + " is not a file");
  return o;
}

oc::GroundTruth generate(const std::string& spec, double tile_size) { return oc::generateFromSpec(spec, tile_size); }

/// The ground truth under a saved run: --map, else the run's map as given, else relative to the JSON's folder.
oc::GroundTruth groundTruthOf(const oc::RunRecord& run, const Options& opt)
{
  constexpr const char* kGenerated = "generated:";
  if (opt.map.empty() && run.map.rfind(kGenerated, 0) == 0)
    return generate(run.map.substr(std::string(kGenerated).size()), run.tile_size);
  std::string path = opt.map;
  if (path.empty())
  {
    const fs::path given(run.map);
    const fs::path beside = fs::path(opt.json).parent_path() / given;
    if (fs::is_regular_file(given))
      path = given.string();
    else if (given.is_relative() && fs::is_regular_file(beside))
      path = beside.string();
    else
      throw oc::MapLoadError(opt.json + ": the run's map '" + run.map + "' is found neither as given nor at " +
                             beside.string() + " (use --map FILE)");
  }
  return oc::loadGroundTruth(path, run.robot_radius);
}

}  // namespace

int main(int argc, char** argv)
{
  oc::cli::setProgramName("coverage_snapshot");
  const Options opt = parse(argc, argv);
  try
  {
    ocr::checkWritable(opt.out);
    oc::RunRecord run;
    oc::GroundTruth truth;
    std::optional<oc::CoverageModel> model;  // the grid from the run's own tile states, when there is no map
    if (!opt.state.empty())
    {
      try
      {
        run = oc::runRecordFromState(oc::loadRunState(opt.state).state);
      }
      catch (const oc::RunStateError& e)
      {
        fail(e.what());
      }
    }
    else if (!opt.json.empty())
    {
      if (!fs::is_regular_file(opt.json))
        fail(opt.json + ": no such file");
      std::vector<oc::RunRecord> runs;
      try
      {
        runs = oc::readRunsJson(opt.json);
      }
      catch (const std::exception& e)
      {
        fail(e.what());
      }
      if (runs.empty())
        fail(opt.json + ": holds no runs");
      if (opt.run >= runs.size())
        fail("--run " + std::to_string(opt.run) + ": " + opt.json + " holds " + std::to_string(runs.size()) +
             (runs.size() == 1 ? " run (0)" : " runs (0.." + std::to_string(runs.size() - 1) + ")"));
      run = std::move(runs[opt.run]);
      if (run.tile_states.empty() || !opt.map.empty())
        truth = groundTruthOf(run, opt);
    }
    else
    {
      truth = generate(opt.generate, 2.0 * opt.robot_radius);
      std::unique_ptr<oc::BacktrackingPlanner> planner;
      try
      {
        planner = oc::makePlanner(opt.planner);
      }
      catch (const std::invalid_argument& e)
      {
        fail(std::string("--planner: ") + e.what());
      }
      oc::NeighbourSensor sensor(truth);
      const oc::Stopwatch coverage_time;
      run = oc::simulateCoverage(truth, "generated:" + opt.generate, sensor, *planner, oc::defaultStart(truth));
      run.robot_radius = opt.robot_radius;
      if (opt.timing > 0)
        std::fprintf(stderr, "coverage_snapshot: coverage of %dx%d tiles: %.0f ms\n", truth.cols, truth.rows,
                     coverage_time.millis());
    }

    if (!opt.state.empty() && !opt.map.empty())
      truth = groundTruthOf(run, opt);
    if (truth.cols == 0 && !run.tile_states.empty())
    {
      if (static_cast<std::size_t>(run.cols) * run.rows != run.tile_states.size())
        fail((opt.json.empty() ? opt.state : opt.json) + ": the run's tile states do not fill its grid");
      model.emplace(run.cols, run.rows, run.grid_origin, run.tile_size);
      for (std::size_t k = 0; k < run.tile_states.size(); ++k)
        if (run.tile_states[k] != oc::TileState::kUnknown)
          model->setState(model->tileAt(static_cast<int>(k)), run.tile_states[k]);
    }
    const int cols = model ? model->cols() : truth.cols, rows = model ? model->rows() : truth.rows;
    ocr::Image image;
    std::vector<double> render_ms;
    for (int k = 0; k < std::max(1, opt.timing); ++k)
    {
      const oc::Stopwatch render_time;
      image = model ? ocr::renderSnapshot(run, *model, opt.snapshot) : ocr::renderSnapshot(run, truth, opt.snapshot);
      render_ms.push_back(render_time.millis());
    }
    const oc::Stopwatch write_time;
    ocr::writePng(opt.out, image);
    const double write_ms = write_time.millis();
    if (opt.timing > 0)
    {
      std::sort(render_ms.begin(), render_ms.end());
      std::fprintf(stderr,
                   "coverage_snapshot: %s: %dx%d tiles, %zu regions, %zu backtracks -> %dx%d px, %ju bytes; render "
                   "median %.1f ms (min %.1f, max %.1f, %zu runs), PNG write %.1f ms\n",
                   opt.out.c_str(), cols, rows, run.regions.size(), run.backtracks.size(), image.width, image.height,
                   static_cast<std::uintmax_t>(fs::file_size(opt.out)), render_ms[render_ms.size() / 2],
                   render_ms.front(), render_ms.back(), render_ms.size(), write_ms);
    }
  }
  catch (const oc::MapLoadError& e)
  {
    fail(e.what());
  }
  catch (const ocr::SnapshotError& e)
  {
    fail(e.what());
  }
  catch (const std::exception& e)
  {
    fail(e.what());
  }
  return 0;
}
