#include "needlesteer/ui/task_runner.hpp"

#include <QCoreApplication>
#include <QEventLoop>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>

namespace needlesteer::ui {

TaskRunner::TaskRunner(QObject* parent) : QObject(parent) {
  poll_.setInterval(50);  // the worker never signals the GUI directly: it is polled
  connect(&poll_, &QTimer::timeout, this, [this] { emit progressChanged(progress_.load()); });
  connect(&watcher_, &QFutureWatcher<Finish>::finished, this, [this] {
    poll_.stop();
    Finish finish = watcher_.result();
    const bool cancelled = cancel_.load();
    const QString title = title_;
    // Idle before the result is shown: showing it may start the next task (the demo's chain).
    busy_ = false;
    emit progressChanged(1.0);
    if (finish) finish();
    emit finished(title, cancelled);
  });
}

TaskRunner::~TaskRunner() {
  cancel_ = true;
  watcher_.waitForFinished();
}

bool TaskRunner::start(const QString& title, Work work) {
  if (busy_) return false;
  busy_ = true;
  title_ = title;
  cancel_ = false;
  progress_ = 0.0;
  poll_.start();
  emit started(title);
  emit progressChanged(0.0);
  watcher_.setFuture(QtConcurrent::run([this, work = std::move(work)]() -> Finish {
    const io::ProgressCallback progress = [this](double fraction) {
      double previous = progress_.load();
      while (fraction > previous && !progress_.compare_exchange_weak(previous, fraction)) {
      }
      return !cancel_.load();
    };
    try {
      return work(progress, cancel_);
    } catch (const std::exception& e) {
      // Nothing should throw; if something does, the window says so instead of the process ending.
      const QString what = QString::fromLocal8Bit(e.what());
      return [this, what] { emit failed(what); };
    }
  }));
  return true;
}

void TaskRunner::waitForIdle() {
  while (busy_) {
    QEventLoop loop;
    connect(this, &TaskRunner::finished, &loop, &QEventLoop::quit);
    loop.exec();
  }
}

}  // namespace needlesteer::ui
