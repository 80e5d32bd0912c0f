#pragma once
// JobRunner: the bridge between engine jobs (engine/jobs) and the GUI thread. A job runs on the engine's
// thread pool with its own cancellation token; its progress and outcome come back as queued Qt signals
// keyed by the job's id, so the window never freezes and each job can be cancelled alone.
#include <QObject>
#include <QString>
#include <functional>
#include <map>
#include <memory>

#include "jobs/thread_pool.hpp"

namespace ambstudio::gui {

class JobRunner : public QObject {
  Q_OBJECT
 public:
  /// What a job hands back: a message for the jobs panel, and what to do with its result on the GUI thread
  /// (may be empty). `deliver` owns the result: it runs once and is then destroyed, so a job's data lives
  /// only as long as the project item it is delivered to; a failed or cancelled job's data dies with it.
  struct Completion {
    QString message;
    std::function<void()> deliver;
  };
  using Work = std::function<Completion(const jobs::ProgressCallback&, const jobs::CancellationToken&)>;

  explicit JobRunner(int threads = 0, QObject* parent = nullptr);
  ~JobRunner() override;

  /// Starts `work` in the background and returns its id at once (ids count from 1).
  int start(const QString& label, Work work);
  /// Asks job `id` to stop (it reports `cancelled` at its next check); unknown or ended ids are ignored.
  void cancel(int id);
  /// Asks every running job to stop.
  void cancel_all();
  int running() const { return static_cast<int>(tokens_.size()); }

 Q_SIGNALS:
  void started(int id, const QString& label);
  void progress(int id, double fraction, const QString& message);
  void finished(int id, const QString& message);
  void cancelled(int id);
  void failed(int id, const QString& error);

 private:
  std::unique_ptr<jobs::ThreadPool> pool_;
  std::map<int, jobs::CancellationToken> tokens_;  ///< the running jobs
  int next_id_ = 1;
};

}  // namespace ambstudio::gui
