// The parts of CoveragePanel (src/rviz/coverage_panel*.cpp) shared between its files. Private: not installed.
#pragma once

#include <QLabel>
#include <QString>
#include <QWidget>

#include <utility>
#include <vector>

namespace online_coverage
{
namespace panel_detail
{
/// The legend, in two columns of six rows: the five tile states as the Tiles display (colour scheme "map")
/// draws them and the region tint, and the markers; what each means is in its tooltip. Every row's name goes
/// into `rows` (with its widgets), so that reportLayout() can check that each one is visible.
QWidget* makeLegend(std::vector<std::pair<QString, std::vector<QWidget*>>>* rows);
}  // namespace panel_detail
}  // namespace online_coverage
