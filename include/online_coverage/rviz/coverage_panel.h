// The rviz panel of the coverage nodelet (online_coverage/CoveragePanel): shows the live
// online_coverage/CoverageStatus (or, in passive mode, says it is a plan preview), a legend of the tile and
// marker colours, and calls the nodelet's ~configure, ~reset and ~snapshot services. It scrolls, so that it
// fits a short dock (1280x720).
//
// Threading: status messages may arrive on whichever thread spins the global callback queue; the panel
// only copies them under a mutex and repaints on the GUI thread. Service calls run on one worker thread
// (at most one call in flight) and post their result back to the GUI thread, so a missing or busy
// nodelet never freezes rviz.
#pragma once

#ifndef Q_MOC_RUN
#include <online_coverage/CoverageStatus.h>
#include <ros/ros.h>
#include <rviz/panel.h>
#endif

#include <QString>
#include <QStringList>

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QShowEvent;
class QTabWidget;
class QTimer;

namespace online_coverage
{
/// What a service call on the worker thread hands back to the GUI thread.
struct PanelCallResult
{
  bool ok = false;
  QString text;
  QStringList planners;  //!< ~configure's available_planners (empty for the other calls)
};

class CoveragePanel : public rviz::Panel
{
  Q_OBJECT
public:
  explicit CoveragePanel(QWidget* parent = nullptr);
  ~CoveragePanel() override;

  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

  /// The namespace of a status topic: "/coverage/status" -> "/coverage", "status" -> "".
  static std::string topicNamespace(const std::string& topic);

protected:
  /// Once, a moment after the panel is first shown: logs whether the Apply button and every row of the legend
  /// (its tab shown for the check) lie fully inside the visible part of the panel and of rviz's window, and
  /// whether that window fits the screen.
  void showEvent(QShowEvent* event) override;

private Q_SLOTS:
  void onTopicEdited();
  void onApply();
  void onReset();
  void onSnapshot();
  void refresh();  //!< repaints the status labels (GUI thread)
  void reportLayout();
  void logFps();  //!< logs rviz's frame-rate readout (OC_RVIZ_FPS_LOG)

private:
  void subscribe(const QString& topic);
  void onStatus(const online_coverage::CoverageStatus::ConstPtr& msg);
  std::string serviceName(const char* service) const;
  /// Calls the nodelet's std_srvs/Trigger service `service` (reset, snapshot) on the worker thread.
  void callTrigger(const char* service);
  /// Runs job on the worker thread and shows its result when it ends. False if a call is in flight.
  bool runInWorker(const QString& what, std::function<PanelCallResult()> job);
  void onCallDone(const PanelCallResult& result);
  void showMessage(const QString& text, bool error);
  void setPlanners(const QStringList& planners, const QString& current);

  ros::NodeHandle nh_;
  ros::Subscriber status_sub_;
  QString topic_ = "/coverage/status";

  std::mutex status_mutex_;  //!< protects status_, status_wall_ and status_dirty_
  std::optional<online_coverage::CoverageStatus> status_;
  ros::WallTime status_wall_;
  bool status_dirty_ = false;
  bool first_status_logged_ = false;
  bool user_picked_ = false;  //!< the user changed the planner or criterion: stop mirroring the status

  std::thread worker_;
  std::atomic<bool> busy_{ false };

  QLineEdit* topic_edit_;
  bool layout_reported_ = false;

  QLabel* state_label_;
  QLabel* coverage_title_;  //!< "Coverage:", or "Preview:" in passive mode
  QLabel* coverage_label_;
  QLabel* tiles_title_;
  QLabel* tiles_label_;
  QLabel* regions_label_;
  QLabel* backtracks_label_;
  QLabel* length_label_;
  QLabel* planner_label_;
  QLabel* expanded_label_;
  QLabel* scans_label_;
  QComboBox* planner_combo_;
  QComboBox* criterion_combo_;
  QPushButton* apply_button_;
  QPushButton* reset_button_;
  QPushButton* snapshot_button_;
  QLabel* message_label_;
  QTabWidget* tabs_;  //!< "Status" and "Legend"
  QWidget* legend_;
  std::vector<std::pair<QString, std::vector<QWidget*>>> legend_rows_;  //!< each legend row's name and widgets
  QTimer* timer_;
};

}  // namespace online_coverage
