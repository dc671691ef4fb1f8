// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/process_worker.h"

#include <QSignalSpy>
#include <QThread>

#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

class ProcessWorkerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }
  test::TempDir tmp_;
};

TEST_F(ProcessWorkerTest, RunsThePipelineOnItsOwnThread) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 11, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  std::atomic<bool> cancel{false};
  QThread thread;
  ProcessWorker worker(cancel);
  worker.moveToThread(&thread);
  thread.start();

  QThread* reporting_thread = nullptr;
  // Direct: the lambda runs where the signal is emitted, i.e. where the pipeline runs.
  QObject::connect(&worker, &ProcessWorker::progressed, &worker,
                   [&](const QString&, double, const QString&) {
                     if (!reporting_thread) reporting_thread = QThread::currentThread();
                   },
                   Qt::DirectConnection);
  QSignalSpy finished(&worker, &ProcessWorker::finished);
  const QString qdir = QString::fromStdString(dir.string());
  QMetaObject::invokeMethod(&worker, [&worker, qdir] { worker.process(qdir, core::PipelineParams{}); },
                            Qt::QueuedConnection);
  ASSERT_TRUE(finished.wait(60000)) << "no result within 60 s";
  thread.quit();
  thread.wait();
  EXPECT_EQ(finished.first().at(0).toString(), qdir);
  EXPECT_TRUE(finished.first().at(1).toString().isEmpty()) << finished.first().at(1).toString().toStdString();
  EXPECT_EQ(reporting_thread, &thread);
  EXPECT_TRUE(std::filesystem::exists(dir / "results" / "traits.json"));
}

TEST_F(ProcessWorkerTest, CancelledRunFailsAndWritesNothing) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 12, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  std::atomic<bool> cancel{true};  // raised before the run: the first check stops it
  ProcessWorker worker(cancel);
  QSignalSpy finished(&worker, &ProcessWorker::finished);
  worker.process(QString::fromStdString(dir.string()), core::PipelineParams{});
  ASSERT_EQ(finished.count(), 1);
  EXPECT_FALSE(finished.first().at(1).toString().isEmpty());
  EXPECT_FALSE(std::filesystem::exists(dir / "results" / "traits.json"));
}

}  // namespace
}  // namespace phenoarm::ui
