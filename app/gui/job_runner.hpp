#pragma once
// JobRunner: the bridge between engine jobs (engine/jobs) and the GUI thread. A job runs on the engine's
// thread pool; its progress and result come back as queued Qt signals, so the window never freezes.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

#include "jobs/thread_pool.hpp"

namespace ambstudio::gui {

class JobRunner : public QObject {
  Q_OBJECT
 public:
  /// The work: gets a progress callback and a cancellation token, returns a message for the status bar.
  using Work = std::function<QString(const jobs::ProgressCallback&, const jobs::CancellationToken&)>;

  explicit JobRunner(int threads = 0, QObject* parent = nullptr);
  ~JobRunner() override;

  /// Starts `work` in the background and returns at once.
  void start(const QString& label, Work work);
  /// Asks every running job to stop.
  void cancel_all();
  int running() const { return running_; }

 Q_SIGNALS:
  void progress(const QString& label, double fraction, const QString& message);
  void finished(const QString& label, const QString& message);
  void failed(const QString& label, const QString& error);

 private:
  std::unique_ptr<jobs::ThreadPool> pool_;
  jobs::CancellationToken token_;
  int running_ = 0;
};

}  // namespace ambstudio::gui
