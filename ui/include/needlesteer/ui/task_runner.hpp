#pragma once
// Long work (import, segmentation, meshing, the dry run) on a worker thread (QtConcurrent), one task at a
// time: the work reports its progress through a callback any thread may call and sees a cancel flag; what it
// returns is a function the GUI thread then runs to show the result, so no widget is touched off its thread.
#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QTimer>
#include <atomic>
#include <functional>

#include "needlesteer/io/imaging/image_import.hpp"

namespace needlesteer::ui {

class TaskRunner : public QObject {
  Q_OBJECT
 public:
  using Finish = std::function<void()>;
  // Runs on the worker thread. `progress` takes the fraction done (0…1) and returns false once cancelled.
  using Work = std::function<Finish(const io::ProgressCallback& progress, const std::atomic<bool>& cancel)>;

  explicit TaskRunner(QObject* parent = nullptr);
  ~TaskRunner() override;

  // False (and nothing starts) while another task runs.
  bool start(const QString& title, Work work);
  bool busy() const { return busy_; }
  QString title() const { return title_; }
  double progress() const { return progress_.load(); }
  void cancel() { cancel_ = true; }
  // Blocks (processing events) until no task runs; for tests and shutdown.
  void waitForIdle();

 signals:
  void started(const QString& title);
  void progressChanged(double fraction);
  // After the Finish function ran (also when cancelled: `cancelled` true).
  void finished(const QString& title, bool cancelled);
  // The work threw (it should not: errors are results); the message says what.
  void failed(const QString& message);

 private:
  QFutureWatcher<Finish> watcher_;
  QTimer poll_;
  std::atomic<double> progress_{0.0};
  std::atomic<bool> cancel_{false};
  bool busy_ = false;
  QString title_;
};

}  // namespace needlesteer::ui
