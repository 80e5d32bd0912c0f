#include "app/gui/job_runner.hpp"

#include <QMetaObject>
#include <QPointer>

#include "core/errors.hpp"

namespace ambstudio::gui {

JobRunner::JobRunner(int threads, QObject* parent)
    : QObject(parent), pool_(std::make_unique<jobs::ThreadPool>(threads)) {}

JobRunner::~JobRunner() {
  token_.cancel();
  pool_.reset();  // waits for the jobs still running; they see the cancelled token and stop at their next check
}

void JobRunner::start(const QString& label, Work work) {
  ++running_;
  QPointer<JobRunner> self(this);
  const jobs::CancellationToken token = token_;
  // Queued invocations run on this object's (the GUI) thread, whichever thread the job is on.
  auto post = [self](std::function<void(JobRunner*)> f) {
    if (!self) return;
    QMetaObject::invokeMethod(self.data(), [self, f] {
      if (self) f(self.data());
    }, Qt::QueuedConnection);
  };
  pool_->submit([=] {
    jobs::ProgressCallback report = [=](double fraction, const std::string& message) {
      post([=](JobRunner* r) { Q_EMIT r->progress(label, fraction, QString::fromStdString(message)); });
    };
    try {
      const QString message = work(report, token);
      post([=](JobRunner* r) { --r->running_, Q_EMIT r->finished(label, message); });
    } catch (const Cancelled&) {
      post([=](JobRunner* r) { --r->running_, Q_EMIT r->failed(label, "cancelled"); });
    } catch (const std::exception& e) {
      const QString what = e.what();
      post([=](JobRunner* r) { --r->running_, Q_EMIT r->failed(label, what); });
    }
  });
}

void JobRunner::cancel_all() {
  token_.cancel();
  token_ = jobs::CancellationToken();
}

}  // namespace ambstudio::gui
