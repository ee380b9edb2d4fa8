// ScenarioMotion: the scenario's obstacles as a run sees them, with people who give way to the robot.
#include <online_coverage/core/scenario.h>

#include <algorithm>
#include <utility>

namespace online_coverage
{
ScenarioMotion::ScenarioMotion(Scenario scenario) : scenario_(std::move(scenario)), people_(scenario_.discs.size())
{
  for (std::size_t k = 0; k < people_.size(); ++k)
    people_[k].position = people_[k].previous = scenario_.discs[k].position(0.0);
}

void ScenarioMotion::advance(double t, const Eigen::Vector2d& robot, double robot_radius)
{
  const double dt = std::max(0.0, t - time_);
  for (std::size_t k = 0; k < people_.size(); ++k)
  {
    const MovingDisc& d = scenario_.discs[k];
    Person& p = people_[k];
    p.previous = p.position;
    if (!d.yields)
    {
      p.position = d.position(t);  // exactly the run's time: the pure function Scenario::snapshot(t) uses
      continue;
    }
    if (!(t > d.start_time) || !(d.speed > 0.0))
      continue;  // stands at its first waypoint
    const double step = d.speed * std::min(dt, t - d.start_time);
    const Eigen::Vector2d next = d.positionAlong(p.along + p.direction * step);
    const double gap = d.radius + robot_radius + kYieldMargin;
    const double d_next = (next - robot).norm(), d_now = (p.position - robot).norm();
    if (d_next < gap && d_next < d_now)
    {
      // The step would bring it too close to the robot: it waits, and after a while turns round.
      p.waiting += dt;
      p.waited += dt;
      if (p.waiting >= kTurnBackAfter)
      {
        p.direction = -p.direction;
        p.waiting = 0.0;
        ++p.turns;
      }
      continue;
    }
    p.waiting = 0.0;
    p.along += p.direction * step;
    p.position = next;
  }
  time_ = std::max(time_, t);
  last_dt_ = dt;
}

ObstacleSnapshot ScenarioMotion::snapshot() const
{
  ObstacleSnapshot s;
  s.time = time_;
  for (std::size_t k = 0; k < people_.size(); ++k)
    s.discs.push_back({ people_[k].position, scenario_.discs[k].radius, static_cast<int>(k) });
  for (std::size_t k = 0; k < scenario_.furniture.size(); ++k)
    if (scenario_.furniture[k].present(time_))
      s.boxes.push_back({ scenario_.furniture[k].min, scenario_.furniture[k].max, static_cast<int>(k) });
  return s;
}

Eigen::Vector2d ScenarioMotion::velocity(std::size_t k) const
{
  return last_dt_ > 0.0 ? Eigen::Vector2d((people_[k].position - people_[k].previous) / last_dt_)
                        : Eigen::Vector2d(0, 0);
}

}  // namespace online_coverage
