// online_coverage/CoveragePanel: the live coverage status and the nodelet's services in rviz.
#include <online_coverage/rviz/coverage_panel.h>

#include "coverage_panel_parts.h"

#include <online_coverage/Configure.h>
#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/ros/tile_colours.h>

#include <std_srvs/Trigger.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/class_loader.hpp>

#include <QComboBox>
#include <QFormLayout>
#include <QFrame>
#include <QGridLayout>
#include <QGroupBox>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollArea>
#include <QShowEvent>
#include <QSignalBlocker>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QWindow>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <utility>

namespace online_coverage
{
namespace
{
constexpr double kStaleSeconds = 5.0;  //!< wall time after which the status is shown as old
const char* const kTopicKey = "Status Topic";
const char* const kTabKey = "Tab";  //!< the tab shown: "Status" or "Legend"

QString num(double v, int decimals) { return QString::number(v, 'f', decimals); }

QLabel* valueLabel()
{
  auto* l = new QLabel("-");
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

QStringList declaredPlanners()
{
  QStringList out;
  try
  {
    pluginlib::ClassLoader<BacktrackingPlanner> loader("online_coverage", "online_coverage::BacktrackingPlanner");
    for (const auto& c : loader.getDeclaredClasses())
      out << QString::fromStdString(c);
  }
  catch (const std::exception& e)
  {
    ROS_WARN_STREAM("CoveragePanel: cannot list the backtracking planners: " << e.what());
  }
  return out;
}
}  // namespace

CoveragePanel::CoveragePanel(QWidget* parent) : rviz::Panel(parent)
{
  // Compact, so that it fits the dock rviz leaves it under the Displays panel on a 1280x720 screen: the topic,
  // the planner and criterion, and the Configure buttons in three rows, then the status and the legend as two
  // tabs. Everything sits in a scroll area as well, for still shorter docks.
  auto* content = new QWidget;
  auto* layout = new QVBoxLayout(content);
  layout->setContentsMargins(4, 3, 4, 3);
  layout->setSpacing(3);

  auto* config = new QGridLayout;
  config->setVerticalSpacing(3);
  config->setHorizontalSpacing(4);
  config->addWidget(new QLabel("Topic:"), 0, 0);
  topic_edit_ = new QLineEdit(topic_);
  topic_edit_->setToolTip("online_coverage/CoverageStatus topic; the services are taken from its namespace");
  config->addWidget(topic_edit_, 0, 1, 1, 2);
  config->addWidget(new QLabel("Planner:"), 1, 0);
  planner_combo_ = new QComboBox;
  planner_combo_->setToolTip("backtracking planner plugin (pluginlib)");
  planner_combo_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  planner_combo_->setMinimumContentsLength(8);
  config->addWidget(planner_combo_, 1, 1);
  criterion_combo_ = new QComboBox;
  criterion_combo_->addItems({ "eq5", "eq2" });
  criterion_combo_->setToolTip("backtracking-point criterion: Eq. 5 (the paper) or Eq. 2 (Viet et al.)");
  config->addWidget(criterion_combo_, 1, 2);
  config->setColumnStretch(1, 1);
  auto* buttons = new QHBoxLayout;
  buttons->setSpacing(4);
  apply_button_ = new QPushButton("Apply");
  apply_button_->setToolTip("~configure: load the planner and criterion and restart the coverage");
  reset_button_ = new QPushButton("Reset");
  reset_button_->setToolTip("~reset: empty OctoMap and tile model, restart");
  snapshot_button_ = new QPushButton("Snapshot");
  snapshot_button_->setToolTip("~snapshot: write snapshot.png into the nodelet's output_dir");
  buttons->addWidget(apply_button_);
  buttons->addWidget(reset_button_);
  buttons->addWidget(snapshot_button_);
  config->addLayout(buttons, 2, 0, 1, 3);
  message_label_ = new QLabel;  // shown only while it has something to say (showMessage)
  message_label_->setWordWrap(true);
  message_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message_label_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  message_label_->hide();
  config->addWidget(message_label_, 3, 0, 1, 3);
  layout->addLayout(config);

  auto* status_box = new QWidget;
  auto* form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form->setContentsMargins(6, 3, 6, 3);
  form->setVerticalSpacing(1);
  form->addRow("State:", state_label_ = valueLabel());
  state_label_->setWordWrap(true);
  coverage_title_ = new QLabel("Coverage:");
  form->addRow(coverage_title_, coverage_label_ = valueLabel());
  coverage_label_->setWordWrap(true);
  tiles_title_ = new QLabel("Tiles covered:");
  form->addRow(tiles_title_, tiles_label_ = valueLabel());
  tiles_label_->setToolTip("covered tiles / known-reachable tiles (sensed traversable, 4-connected to the start)");
  form->addRow("Regions:", regions_label_ = valueLabel());
  form->addRow("Backtracks:", backtracks_label_ = valueLabel());
  form->addRow("Length:", length_label_ = valueLabel());
  length_label_->setWordWrap(true);
  length_label_->setToolTip("the coverage path: the boustrophedon lanes plus the backtracks [tiles]");
  form->addRow("Planner:", planner_label_ = valueLabel());
  form->addRow("Search:", expanded_label_ = valueLabel());
  expanded_label_->setWordWrap(true);
  expanded_label_->setToolTip("the backtracking planner's work: tiles expanded, peak held, and its time");
  form->addRow("Scans:", scans_label_ = valueLabel());
  status_box->setLayout(form);
  // The status and the legend share one place below Configure, as tabs (short docks).
  tabs_ = new QTabWidget;
  tabs_->addTab(status_box, "Status");
  legend_ = panel_detail::makeLegend(&legend_rows_);
  tabs_->addTab(legend_, "Legend");
  tabs_->setTabToolTip(1, "the tile colours of the Tiles display and the markers");
  layout->addWidget(tabs_);
  layout->addStretch(1);

  auto* scroll = new QScrollArea;
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  auto* outer = new QVBoxLayout;
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(scroll);
  setLayout(outer);

  setPlanners(declaredPlanners(), "online_coverage/TWPS");

  connect(topic_edit_, &QLineEdit::editingFinished, this, &CoveragePanel::onTopicEdited);
  connect(tabs_, &QTabWidget::currentChanged, this, [this](int) { Q_EMIT configChanged(); });
  connect(apply_button_, &QPushButton::clicked, this, &CoveragePanel::onApply);
  connect(reset_button_, &QPushButton::clicked, this, &CoveragePanel::onReset);
  connect(snapshot_button_, &QPushButton::clicked, this, &CoveragePanel::onSnapshot);
  connect(planner_combo_, QOverload<int>::of(&QComboBox::activated), this, [this](int) { user_picked_ = true; });
  connect(criterion_combo_, QOverload<int>::of(&QComboBox::activated), this, [this](int) { user_picked_ = true; });

  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &CoveragePanel::refresh);
  timer_->start(500);
  refresh();

  // OC_RVIZ_FPS_LOG=SECONDS: log rviz's own frame-rate readout (its status bar) that often, for measuring
  // rviz's frame rate under Xvfb (test/rviz/measure_fps.sh).
  if (const char* every = std::getenv("OC_RVIZ_FPS_LOG"))
  {
    const double seconds = std::atof(every);
    if (seconds > 0.0)
    {
      auto* fps_timer = new QTimer(this);
      connect(fps_timer, &QTimer::timeout, this, &CoveragePanel::logFps);
      fps_timer->start(static_cast<int>(seconds * 1000.0));
    }
  }
}

void CoveragePanel::logFps()
{
  for (const QLabel* label : window()->findChildren<QLabel*>())
    if (label->text().endsWith(" fps"))
    {
      ROS_INFO_STREAM("CoveragePanel: rviz frame rate " << label->text().toStdString());
      return;
    }
}

CoveragePanel::~CoveragePanel()
{
  status_sub_.shutdown();
  if (worker_.joinable())
    worker_.join();  // a call waits at most kServiceWaitSeconds for its service, then as long as the nodelet takes
}

void CoveragePanel::onInitialize() { subscribe(topic_); }

void CoveragePanel::load(const rviz::Config& config)
{
  rviz::Panel::load(config);
  QString topic;
  QString tab;
  if (config.mapGetString(kTabKey, &tab))
  {
    for (int k = 0; k < tabs_->count(); ++k)
      if (tabs_->tabText(k) == tab)
        tabs_->setCurrentIndex(k);
  }
  if (config.mapGetString(kTopicKey, &topic) && !topic.trimmed().isEmpty())
  {
    topic_edit_->setText(topic.trimmed());
    subscribe(topic.trimmed());
  }
}

void CoveragePanel::save(rviz::Config config) const
{
  rviz::Panel::save(config);
  config.mapSetValue(kTopicKey, topic_);
  config.mapSetValue(kTabKey, tabs_->tabText(tabs_->currentIndex()));
}

std::string CoveragePanel::topicNamespace(const std::string& topic)
{
  const auto slash = topic.rfind('/');
  if (slash == std::string::npos || slash == 0)
    return "";
  return topic.substr(0, slash);
}

std::string CoveragePanel::serviceName(const char* service) const
{
  const std::string topic = topic_.toStdString();
  const std::string ns = topicNamespace(topic);
  if (ns.empty())
    return (!topic.empty() && topic[0] == '/' ? "/" : "") + std::string(service);
  return ns + "/" + service;
}

void CoveragePanel::subscribe(const QString& topic)
{
  if (topic == topic_ && status_sub_)
    return;
  topic_ = topic;
  status_sub_.shutdown();
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.reset();
    status_dirty_ = true;
  }
  first_status_logged_ = false;
  try
  {
    status_sub_ = nh_.subscribe(topic_.toStdString(), 5, &CoveragePanel::onStatus, this);
    ROS_INFO_STREAM("CoveragePanel: status from " << topic_.toStdString() << ", services " << serviceName("configure")
                                                  << ", " << serviceName("reset") << ", " << serviceName("snapshot"));
    showMessage("", false);
  }
  catch (const ros::Exception& e)  // an invalid topic name
  {
    showMessage(QString("cannot subscribe to '%1': %2").arg(topic_, e.what()), true);
  }
  refresh();
}

void CoveragePanel::onTopicEdited()
{
  const QString topic = topic_edit_->text().trimmed();
  if (topic.isEmpty() || topic == topic_)
    return;
  subscribe(topic);
  Q_EMIT configChanged();
}

void CoveragePanel::onStatus(const online_coverage::CoverageStatus::ConstPtr& msg)
{
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_ = *msg;
    status_wall_ = ros::WallTime::now();
    status_dirty_ = true;
  }
  QMetaObject::invokeMethod(this, "refresh", Qt::QueuedConnection);
}

void CoveragePanel::refresh()
{
  std::optional<online_coverage::CoverageStatus> status;
  ros::WallTime when;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status = status_;
    when = status_wall_;
    status_dirty_ = false;
  }
  if (!status)
  {
    state_label_->setText(QString("<i>no status on %1 yet</i>").arg(topic_.toHtmlEscaped()));
    for (QLabel* l : { coverage_label_, tiles_label_, regions_label_, backtracks_label_, length_label_, planner_label_,
                       expanded_label_, scans_label_ })
      l->setText("-");
    return;
  }
  const auto& s = *status;
  if (!first_status_logged_)
  {
    first_status_logged_ = true;
    ROS_INFO_STREAM("CoveragePanel: first status on " << topic_.toStdString() << ": " << s.state << ", "
                                                      << s.covered_tiles << " tiles covered");
  }
  const double age = (ros::WallTime::now() - when).toSec();
  QString colour = "#2a7ab0";
  if (s.state == online_coverage::CoverageStatus::COMPLETE)
    colour = "#2e8b2e";
  else if (s.state == online_coverage::CoverageStatus::BACKTRACKING)
    colour = "#c0392b";
  else if (s.state == online_coverage::CoverageStatus::WAITING)
    colour = "#7f7f7f";
  QString state =
      QString("<b><font color='%1'>%2</font></b>").arg(colour, QString::fromStdString(s.state).toHtmlEscaped());
  if (age > kStaleSeconds)
    state += QString(" <font color='#c0392b'>(no status for %1 s)</font>").arg(num(age, 0));
  // Passive mode (bag.launch): the counts are a plan on what was sensed; nothing was driven or covered.
  const bool preview = s.preview || s.state == online_coverage::CoverageStatus::PASSIVE;
  if (preview)
  {
    state += " <i>(plan preview: nothing is driven)</i>";
    coverage_title_->setText("Preview:");
    coverage_label_->setText(
        QString("would cover %1 of %2 known reachable tiles").arg(s.covered_tiles).arg(s.known_reachable_tiles));
    tiles_title_->setText("Tiles planned:");
    tiles_label_->setText(QString("%1 / %2 reachable").arg(s.covered_tiles).arg(s.known_reachable_tiles));
  }
  else
  {
    coverage_title_->setText("Coverage:");
    coverage_label_->setText(QString("<b>%1 %</b>").arg(num(100.0 * s.coverage_rate, 1)));
    tiles_title_->setText("Tiles covered:");
    tiles_label_->setText(QString("%1 / %2 reachable").arg(s.covered_tiles).arg(s.known_reachable_tiles));
  }
  state_label_->setText(state);
  regions_label_->setText(QString::number(s.regions));
  backtracks_label_->setText(QString("%1 (fallback points %2)").arg(s.backtracks).arg(s.fallback_points));
  length_label_->setText(QString("<b>%1</b> tiles%2: %3 lanes + %4 backtracking")
                             .arg(num(s.coverage_length, 1), preview ? " planned" : "", num(s.boustrophedon_length, 1),
                                  num(s.backtracking_length, 1)));
  QString planner = QString::fromStdString(s.planner);
  planner_label_->setToolTip(planner);
  if (planner.startsWith("online_coverage/"))
    planner = planner.mid(16);
  planner_label_->setText(
      QString("<b>%1</b>, %2, %3")
          .arg(planner.toHtmlEscaped(), QString::fromStdString(s.criterion), QString::fromStdString(s.selection)));
  expanded_label_->setText(QString("%1 expanded (peak held %2), %3 s")
                               .arg(static_cast<qulonglong>(s.planner_expanded))
                               .arg(static_cast<qulonglong>(s.planner_peak_held))
                               .arg(num(s.planner_seconds, 4)));
  scans_label_->setText(QString("%1 inserted, %2 rejected").arg(s.scans_inserted).arg(s.scans_rejected));
  if (!user_picked_)
  {
    setPlanners({}, QString::fromStdString(s.planner));
    const int c = criterion_combo_->findText(QString::fromStdString(s.criterion));
    if (c >= 0)
      criterion_combo_->setCurrentIndex(c);
  }
}

void CoveragePanel::showEvent(QShowEvent* event)
{
  rviz::Panel::showEvent(event);
  if (!layout_reported_)
  {
    layout_reported_ = true;
    QTimer::singleShot(2000, this, &CoveragePanel::reportLayout);  // after rviz has laid out its docks
  }
}

void CoveragePanel::reportLayout()
{
  QWidget* win = window();
  const auto text = [](const QRect& r) {
    return QString("%1x%2+%3+%4").arg(r.width()).arg(r.height()).arg(r.x()).arg(r.y()).toStdString();
  };
  // Whether all of w can be painted (not clipped by the scroll area, the dock or the window) and lies inside
  // rviz's window.
  const auto whole = [win](const QWidget* w) {
    const QRect visible = w->visibleRegion().boundingRect();
    const QRect in_window(w->mapTo(win, QPoint(0, 0)), w->size());
    return w->isVisible() && visible == w->rect() && win->rect().contains(in_window);
  };
  const QRect apply_rect(apply_button_->mapTo(win, QPoint(0, 0)), apply_button_->size());
  const bool apply_whole = whole(apply_button_);
  const QScreen* screen = win->windowHandle() ? win->windowHandle()->screen() : QGuiApplication::primaryScreen();
  const QRect screen_rect = screen ? screen->geometry() : QRect();
  const bool fits = screen_rect.contains(win->frameGeometry());
  const std::string summary = "CoveragePanel: Apply button " + text(apply_rect) + " in a " +
                              text(win->frameGeometry()) + " window on a " + text(screen_rect) +
                              " screen: " + (apply_whole ? "fully visible" : "cut off") + ", window " +
                              (fits ? "fits the screen" : "larger than the screen");
  if (apply_whole && fits)
    ROS_INFO_STREAM(summary);
  else
    ROS_WARN_STREAM(summary << " (scroll the Coverage panel, or give rviz's left dock more height)");

  // The legend's rows, with the Legend tab shown for the measurement (and the tab the user had put back; the
  // signals blocked, so that rviz does not see a change of the config).
  const QSignalBlocker block(tabs_);
  const int shown = tabs_->currentIndex();
  tabs_->setCurrentWidget(legend_);
  legend_->layout()->activate();
  QStringList cut;
  for (const auto& [name, widgets] : legend_rows_)
    if (!std::all_of(widgets.begin(), widgets.end(), whole))
      cut << name;
  tabs_->setCurrentIndex(shown);
  const std::size_t rows = legend_rows_.size();
  if (cut.isEmpty())
    ROS_INFO_STREAM("CoveragePanel: legend: all " << rows << " rows fully visible");
  else
    ROS_WARN_STREAM("CoveragePanel: legend: " << cut.size() << " of " << rows
                                              << " rows cut off: " << cut.join(", ").toStdString());
}

}  // namespace online_coverage

PLUGINLIB_EXPORT_CLASS(online_coverage::CoveragePanel, rviz::Panel)

// AUTOMOC: the moc output of coverage_panel.h, compiled here (once) rather than as a file of its own.
#include "online_coverage/rviz/moc_coverage_panel.cpp"
