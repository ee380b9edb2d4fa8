// CoveragePanel: the Legend tab.
#include "coverage_panel_parts.h"

#include <online_coverage/ros/tile_colours.h>

#include <QColor>
#include <QGridLayout>
#include <QPainter>
#include <QPixmap>
#include <QRegularExpression>

#include <algorithm>

namespace online_coverage
{
namespace panel_detail
{
namespace
{
/// A small square of a colour with a thin dark border, for the legend.
QLabel* swatch(const Rgba8& c, bool round = false)
{
  const int side = 12;
  QPixmap pixmap(side, side);
  pixmap.fill(Qt::transparent);
  QPainter painter(&pixmap);
  painter.setRenderHint(QPainter::Antialiasing, round);
  painter.setPen(QColor(60, 60, 60));
  painter.setBrush(QColor(c.r, c.g, c.b));
  if (round)
    painter.drawEllipse(1, 1, side - 2, side - 2);
  else
    painter.drawRect(0, 0, side - 1, side - 1);
  painter.end();
  auto* l = new QLabel;
  l->setPixmap(pixmap);
  l->setFixedSize(side, side);
  return l;
}

}  // namespace

QWidget* makeLegend(std::vector<std::pair<QString, std::vector<QWidget*>>>* rows)
{
  auto* box = new QWidget;
  auto* grid = new QGridLayout;
  grid->setContentsMargins(6, 3, 6, 3);
  grid->setVerticalSpacing(1);
  grid->setHorizontalSpacing(5);
  int row[2] = { 0, 0 };
  auto add = [&](int column, QLabel* mark, const QString& name, const QString& meaning) {
    auto* text = new QLabel(name);
    text->setToolTip(meaning);
    mark->setToolTip(meaning);
    grid->addWidget(mark, row[column], 2 * column, Qt::AlignVCenter);
    grid->addWidget(text, row[column], 2 * column + 1);
    ++row[column];
    rows->push_back({ QString(name).remove(QRegularExpression("<[^>]*>")), { mark, text } });
  };
  for (TileState s : kAllTileStates)
    add(0, swatch(tileColour(s)), toString(s), tileMeaning(s));
  add(0, swatch(Rgba8{ 120, 170, 230, 255 }), "<i>tint: region</i>",
      "covered tiles are tinted by their region (the Regions display, one shade per region)");
  add(1, swatch(kStartColour, true), "S<sub>i</sub> start", "start of region i; its label sits above-left");
  add(1, swatch(kEndColour, true), "E<sub>i</sub> end",
      "end of region i, a critical point; its label sits below-right");
  add(1, swatch(kBacktrackColour), "backtrack", "the path from E_i to S_(i+1)");
  add(1, swatch(kBacktrackingPointColour, true), "BL points", "the backtracking points");
  add(1, swatch(kCriticalPointColour, true), "critical", "where the last backtrack started");
  add(1, swatch(kFootprintColour, true), "robot", "the footprint: a disc of ~robot_radius, the arrow its heading");
  grid->setRowStretch(std::max(row[0], row[1]), 1);  // the rows stay compact when the Status tab is taller
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);
  box->setLayout(grid);
  return box;
}
}  // namespace panel_detail
}  // namespace online_coverage
