#include "app/gui/job_runner.hpp"

#include <QMetaObject>
#include <QPointer>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::gui {

JobRunner::JobRunner(int threads, QObject* parent)
    : QObject(parent), pool_(std::make_unique<jobs::ThreadPool>(threads)) {}

JobRunner::~JobRunner() {
  cancel_all();
  pool_.reset();  // waits for the jobs still running; they see their cancelled tokens and stop at their next check
}

namespace {

// Queued invocations run on the runner's (the GUI) thread, whichever thread the job is on; none runs after
// the runner is gone. `self` is made on the GUI thread.
void post(const QPointer<JobRunner>& self, std::function<void(JobRunner*)> f) {
  if (!self) return;
  QMetaObject::invokeMethod(self.data(), [self, f = std::move(f)] {
    if (self) f(self.data());
  }, Qt::QueuedConnection);
}

}  // namespace

int JobRunner::start(const QString& label, Work work) {
  const int id = next_id_++;
  const jobs::CancellationToken token;
  tokens_.emplace(id, token);
  Q_EMIT started(id, label);
  const QPointer<JobRunner> self(this);
  pool_->submit([self, id, token, work = std::move(work)] {
    jobs::ProgressCallback report = [self, id](double fraction, const std::string& message) {
      const QString text = QString::fromStdString(valid_utf8(message));
      post(self, [id, fraction, text](JobRunner* r) { Q_EMIT r->progress(id, fraction, text); });
    };
    auto end = [self, id](std::function<void(JobRunner*)> signal) {
      post(self, [id, signal = std::move(signal)](JobRunner* r) {
        r->tokens_.erase(id);
        signal(r);
      });
    };
    try {
      auto done = std::make_shared<Completion>(work(report, token));
      end([id, done](JobRunner* r) {
        if (done->deliver) done->deliver();
        done->deliver = nullptr;  // frees what the job delivered, now owned by its receiver
        Q_EMIT r->finished(id, done->message);
      });
    } catch (const Cancelled&) {
      end([id](JobRunner* r) { Q_EMIT r->cancelled(id); });
    } catch (const std::exception& e) {
      const QString what = QString::fromStdString(valid_utf8(e.what()));
      end([id, what](JobRunner* r) { Q_EMIT r->failed(id, what); });
    }
  });
  return id;
}

void JobRunner::cancel(int id) {
  if (const auto it = tokens_.find(id); it != tokens_.end()) it->second.cancel();
}

void JobRunner::cancel_all() {
  for (auto& [id, token] : tokens_) token.cancel();
}

}  // namespace ambstudio::gui
