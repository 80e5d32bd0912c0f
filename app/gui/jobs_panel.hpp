#pragma once
// JobsPanel: one row per job of a JobRunner — its name, its own progress bar, elapsed time, estimated time
// left, its state (running, finished, cancelled, failed, with the full message) and a Cancel button.
#include <QElapsedTimer>
#include <QWidget>
#include <map>

class QTreeWidget;
class QTreeWidgetItem;
class QProgressBar;
class QPushButton;

namespace ambstudio::gui {

class JobRunner;

class JobsPanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { kName, kProgress, kElapsed, kRemaining, kState, kCancel };
  explicit JobsPanel(JobRunner* runner, QWidget* parent = nullptr);

  /// The text in the state column of job `id` ("running", "finished: …", "cancelled", "failed: …"), or empty.
  QString state_text(int id) const;
  /// The Cancel button of job `id` (for tests), or nullptr once the job has ended.
  QPushButton* cancel_button(int id) const;
  QTreeWidget* tree() const { return tree_; }

 private:
  struct Row {
    QTreeWidgetItem* item;
    QProgressBar* bar;
    QPushButton* cancel;
    QElapsedTimer clock;
    double fraction = 0;
  };
  void add(int id, const QString& label);
  void update_progress(int id, double fraction, const QString& message);
  void end(int id, const QString& state, const QString& detail);
  void refresh_times();
  void clear_ended();

  JobRunner* runner_;
  QTreeWidget* tree_;
  std::map<int, Row> rows_;
};

/// "12 s", "3 min 05 s", "1 h 02 min": a duration for a person.
QString duration_text(double seconds);

}  // namespace ambstudio::gui
