#include "app/gui/jobs_panel.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "app/gui/job_runner.hpp"

namespace ambstudio::gui {

QString duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return QString("%1 s").arg(s);
  if (s < 3600) return QString("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QChar('0'));
  return QString("%1 h %2 min").arg(s / 3600).arg((s % 3600) / 60, 2, 10, QChar('0'));
}

JobsPanel::JobsPanel(JobRunner* runner, QWidget* parent) : QWidget(parent), runner_(runner), tree_(new QTreeWidget) {
  tree_->setColumnCount(6);
  tree_->setHeaderLabels({"Job", "Progress", "Elapsed", "Left", "State", ""});
  tree_->setRootIsDecorated(false);
  tree_->header()->setSectionResizeMode(kName, QHeaderView::ResizeToContents);
  tree_->header()->setSectionResizeMode(kState, QHeaderView::Stretch);
  tree_->header()->setStretchLastSection(false);
  auto* clear = new QPushButton("Clear ended");
  clear->setToolTip("Remove finished, cancelled and failed jobs from the list");
  connect(clear, &QPushButton::clicked, this, &JobsPanel::clear_ended);
  auto* cancel_all = new QPushButton("Cancel all");
  connect(cancel_all, &QPushButton::clicked, runner_, &JobRunner::cancel_all);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch();
  buttons->addWidget(cancel_all);
  buttons->addWidget(clear);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(tree_);
  layout->addLayout(buttons);

  connect(runner_, &JobRunner::started, this, &JobsPanel::add);
  connect(runner_, &JobRunner::progress, this, &JobsPanel::update_progress);
  connect(runner_, &JobRunner::finished, this, [this](int id, const QString& m) { end(id, "finished", m); });
  connect(runner_, &JobRunner::cancelled, this, [this](int id) { end(id, "cancelled", {}); });
  connect(runner_, &JobRunner::failed, this, [this](int id, const QString& e) { end(id, "failed", e); });
  auto* timer = new QTimer(this);
  connect(timer, &QTimer::timeout, this, &JobsPanel::refresh_times);
  timer->start(1000);
}

void JobsPanel::add(int id, const QString& label) {
  Row row;
  row.item = new QTreeWidgetItem(tree_, {label, {}, duration_text(0), "…", "running"});
  row.bar = new QProgressBar;
  row.bar->setRange(0, 1000);
  row.bar->setMinimumWidth(80);
  row.cancel = new QPushButton("Cancel");
  row.cancel->setToolTip("Stop this job; what it computed so far is discarded");
  connect(row.cancel, &QPushButton::clicked, this, [this, id] { runner_->cancel(id); });
  tree_->setItemWidget(row.item, kProgress, row.bar);
  tree_->setItemWidget(row.item, kCancel, row.cancel);
  row.clock.start();
  tree_->scrollToItem(row.item);  // the new job and its Cancel in sight
  rows_.emplace(id, std::move(row));
}

void JobsPanel::update_progress(int id, double fraction, const QString& message) {
  const auto it = rows_.find(id);
  if (it == rows_.end() || !it->second.cancel) return;
  it->second.fraction = fraction;
  it->second.bar->setValue(int(std::lround(1000 * std::clamp(fraction, 0.0, 1.0))));
  it->second.item->setText(kState, "running: " + message);
}

// Elapsed time, and the time left extrapolated from the share done (once there is enough of it to go by).
void JobsPanel::refresh_times() {
  for (auto& [id, row] : rows_) {
    if (!row.cancel) continue;
    const double elapsed = row.clock.elapsed() / 1000.0;
    row.item->setText(kElapsed, duration_text(elapsed));
    row.item->setText(kRemaining, row.fraction > 0.01 ? duration_text(elapsed * (1 - row.fraction) / row.fraction) : "…");
  }
}

void JobsPanel::end(int id, const QString& state, const QString& detail) {
  const auto it = rows_.find(id);
  if (it == rows_.end()) return;
  Row& row = it->second;
  const QString text = detail.isEmpty() ? state : state + ": " + detail;
  row.item->setText(kElapsed, duration_text(row.clock.elapsed() / 1000.0));
  row.item->setText(kRemaining, {});
  row.item->setText(kState, text);
  row.item->setToolTip(kState, text);
  const QColor colour = state == "finished" ? QColor(0, 120, 0) : state == "cancelled" ? QColor(120, 120, 120) : QColor(176, 0, 32);
  row.item->setForeground(kState, colour);
  if (state == "finished") row.bar->setValue(1000);
  tree_->removeItemWidget(row.item, kCancel);  // deletes the button
  row.cancel = nullptr;
}

void JobsPanel::clear_ended() {
  for (auto it = rows_.begin(); it != rows_.end();) {
    if (it->second.cancel) {
      ++it;
      continue;
    }
    delete it->second.item;
    it = rows_.erase(it);
  }
}

QString JobsPanel::state_text(int id) const {
  const auto it = rows_.find(id);
  return it == rows_.end() ? QString() : it->second.item->text(kState);
}

QPushButton* JobsPanel::cancel_button(int id) const {
  const auto it = rows_.find(id);
  return it == rows_.end() ? nullptr : it->second.cancel;
}

}  // namespace ambstudio::gui
