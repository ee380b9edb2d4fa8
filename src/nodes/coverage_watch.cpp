// coverage_watch: follows /coverage/status, prints a progress line every few seconds, and when the
// coverage is complete calls /coverage/save, prints the summary and exits 0 (a launch file marks it
// required, so the whole run ends with it). Exits 1 after ~timeout wall seconds without completion.
//
// Parameters: ~status (default /coverage/status), ~save_service (/coverage/save), ~timeout (600 s),
// ~progress_period (5 s of wall time).
#include <online_coverage/CoverageStatus.h>

#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cstdio>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "coverage_watch");
  ros::NodeHandle nh, pnh("~");
  std::string status_topic = pnh.param<std::string>("status", "/coverage/status");
  std::string save_service = pnh.param<std::string>("save_service", "/coverage/save");
  const double timeout = pnh.param("timeout", 600.0);
  const double period = pnh.param("progress_period", 5.0);

  online_coverage::CoverageStatus last;
  bool have = false;
  auto sub = nh.subscribe<online_coverage::CoverageStatus>(status_topic, 10,
                                                           [&](const online_coverage::CoverageStatus::ConstPtr& s) {
                                                             last = *s;
                                                             have = true;
                                                           });
  const ros::WallTime t0 = ros::WallTime::now();
  ros::WallTime next_print = t0;
  ros::WallRate rate(20.0);
  while (ros::ok())
  {
    ros::spinOnce();
    const double elapsed = (ros::WallTime::now() - t0).toSec();
    if (have && ros::WallTime::now() >= next_print)
    {
      next_print += ros::WallDuration(period);
      std::printf(
          "[%6.1f s] %-12s covered %5u tiles (%.1f %% of %u known reachable), %u regions, length %.1f tiles, "
          "%u scans\n",
          elapsed, last.state.c_str(), last.covered_tiles, 100.0 * last.coverage_rate, last.known_reachable_tiles,
          last.regions, last.coverage_length, last.scans_inserted);
      std::fflush(stdout);
    }
    if (have && last.state == online_coverage::CoverageStatus::COMPLETE)
    {
      std_srvs::Trigger save;
      if (ros::service::waitForService(save_service, ros::Duration(5.0)) && ros::service::call(save_service, save))
        std::printf("%s\n", save.response.message.c_str());
      else
        std::fprintf(stderr, "coverage_watch: %s failed%s%s\n", save_service.c_str(),
                     save.response.message.empty() ? "" : ": ", save.response.message.c_str());
      std::printf(
          "coverage complete after %.1f s wall: %u tiles covered (%.1f %% of %u known reachable), %u regions, "
          "%u backtracks, length %.2f tiles (boustrophedon %.2f, backtracking %.2f), %u fallback points, "
          "planner %s: %.4f s, %lu tiles expanded; %u scans (%u rejected), last scan %.2f ms\n",
          elapsed, last.covered_tiles, 100.0 * last.coverage_rate, last.known_reachable_tiles, last.regions,
          last.backtracks, last.coverage_length, last.boustrophedon_length, last.backtracking_length,
          last.fallback_points, last.planner.c_str(), last.planner_seconds,
          static_cast<unsigned long>(last.planner_expanded), last.scans_inserted, last.scans_rejected,
          1e3 * last.last_scan_seconds);
      return save.response.success ? 0 : 1;
    }
    if (elapsed > timeout)
    {
      std::fprintf(stderr, "coverage_watch: coverage not complete after %.0f s (state '%s', %u tiles covered)\n",
                   timeout, have ? last.state.c_str() : "no status", have ? last.covered_tiles : 0u);
      return 1;
    }
    rate.sleep();
  }
  return 1;
}
