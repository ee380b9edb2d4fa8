// CoveragePanel: the service calls (~configure, ~reset, ~snapshot) on a worker thread, and their outcome.
#include <online_coverage/rviz/coverage_panel.h>

#include <online_coverage/Configure.h>

#include <std_srvs/Trigger.h>

#include <QComboBox>
#include <QLabel>
#include <QMetaObject>
#include <QPushButton>

#include <exception>
#include <string>
#include <utility>

namespace online_coverage
{
namespace
{
constexpr double kServiceWaitSeconds = 1.0;  //!< how long a call waits for the service to appear

/// Waits for the service (bounded), then calls it. Runs on the worker thread only.
template <class Srv>
bool callService(const std::string& name, Srv& srv, QString* error)
{
  if (!ros::ok())
  {
    *error = "ROS is shutting down";
    return false;
  }
  if (!ros::service::waitForService(name, ros::Duration(kServiceWaitSeconds)))
  {
    *error =
        QString("service %1 is not available (is the coverage nodelet running?)").arg(QString::fromStdString(name));
    return false;
  }
  if (!ros::service::call(name, srv))
  {
    *error = QString("call of %1 failed").arg(QString::fromStdString(name));
    return false;
  }
  return true;
}
}  // namespace

void CoveragePanel::setPlanners(const QStringList& planners, const QString& current)
{
  const QString keep = current.isEmpty() ? planner_combo_->currentText() : current;
  if (!planners.isEmpty())
  {
    planner_combo_->clear();
    planner_combo_->addItems(planners);
  }
  if (keep.isEmpty())
    return;
  int i = planner_combo_->findText(keep);
  if (i < 0)
  {
    planner_combo_->addItem(keep);
    i = planner_combo_->count() - 1;
  }
  planner_combo_->setCurrentIndex(i);
}

void CoveragePanel::showMessage(const QString& text, bool error)
{
  message_label_->setText(error ? QString("<font color='#c0392b'>%1</font>").arg(text.toHtmlEscaped())
                                : text.toHtmlEscaped());
  message_label_->setVisible(!text.isEmpty());
}

bool CoveragePanel::runInWorker(const QString& what, std::function<PanelCallResult()> job)
{
  if (busy_)
  {
    showMessage("a service call is still running", true);
    return false;
  }
  if (worker_.joinable())
    worker_.join();  // finished: busy_ is cleared as its last step
  busy_ = true;
  for (QPushButton* b : { apply_button_, reset_button_, snapshot_button_ })
    b->setEnabled(false);
  showMessage(what + " ...", false);
  worker_ = std::thread([this, job = std::move(job)] {
    PanelCallResult result;
    try
    {
      result = job();
    }
    catch (const std::exception& e)
    {
      result.ok = false;
      result.text = e.what();
    }
    // Queued to the GUI thread; the destructor joins this thread first, and Qt drops events of a deleted object.
    QMetaObject::invokeMethod(
        this, [this, result] { onCallDone(result); }, Qt::QueuedConnection);
    busy_ = false;
  });
  return true;
}

void CoveragePanel::onCallDone(const PanelCallResult& result)
{
  for (QPushButton* b : { apply_button_, reset_button_, snapshot_button_ })
    b->setEnabled(true);
  if (!result.planners.isEmpty())
    setPlanners(result.planners, QString());
  showMessage(result.text, !result.ok);
  if (result.ok)
    ROS_INFO_STREAM("CoveragePanel: " << result.text.toStdString());
  else
    ROS_WARN_STREAM("CoveragePanel: " << result.text.toStdString());
}

void CoveragePanel::onApply()
{
  online_coverage::Configure srv;
  srv.request.backtracking_planner = planner_combo_->currentText().trimmed().toStdString();
  srv.request.criterion = criterion_combo_->currentText().toStdString();
  const std::string name = serviceName("configure");
  if (runInWorker(QString("calling %1").arg(QString::fromStdString(name)), [name, srv]() mutable {
        PanelCallResult r;
        if (!callService(name, srv, &r.text))
          return r;
        r.ok = srv.response.success;
        r.text = QString::fromStdString(srv.response.message);
        for (const auto& p : srv.response.available_planners)
          r.planners << QString::fromStdString(p);
        return r;
      }))
    user_picked_ = false;  // mirror the status again once the nodelet has applied it
}

void CoveragePanel::callTrigger(const char* service)
{
  const std::string name = serviceName(service);
  runInWorker(QString("calling %1").arg(QString::fromStdString(name)), [name] {
    PanelCallResult r;
    std_srvs::Trigger srv;
    if (!callService(name, srv, &r.text))
      return r;
    r.ok = srv.response.success;
    r.text = QString::fromStdString(srv.response.message);
    return r;
  });
}

void CoveragePanel::onReset() { callTrigger("reset"); }

void CoveragePanel::onSnapshot() { callTrigger("snapshot"); }

}  // namespace online_coverage
