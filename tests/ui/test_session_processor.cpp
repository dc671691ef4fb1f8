// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_processor.h"

#include <QSignalSpy>

#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

QString qpath(const std::filesystem::path& p) {
  return QString::fromStdString(p.string());
}

class SessionProcessorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }
  test::TempDir tmp_;
};

TEST_F(SessionProcessorTest, ProcessesOnAnotherThreadAndWritesResults) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 7, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  SessionProcessor processor;
  QSignalSpy progressed(&processor, &SessionProcessor::progressed);
  QSignalSpy succeeded(&processor, &SessionProcessor::succeeded);
  QSignalSpy failed(&processor, &SessionProcessor::failed);

  ASSERT_TRUE(processor.start(qpath(dir)));
  EXPECT_TRUE(processor.busy());  // start() returns at once; the run goes on elsewhere
  EXPECT_EQ(succeeded.count(), 0);
  EXPECT_EQ(processor.runningDir(), qpath(dir));
  EXPECT_FALSE(processor.start(qpath(dir))) << "a second run must wait for the first";
  ASSERT_TRUE(succeeded.wait(60000)) << "no result within 60 s";
  EXPECT_EQ(failed.count(), 0);
  EXPECT_EQ(succeeded.first().at(0).toString(), qpath(dir));
  EXPECT_FALSE(processor.busy());
  EXPECT_TRUE(std::filesystem::exists(dir / "results" / "traits.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "results" / "segmented.pcd"));
  // The pipeline reports its stages from 0 to 1 (core/pipeline.cpp).
  ASSERT_GE(progressed.count(), 2);
  EXPECT_DOUBLE_EQ(progressed.last().at(1).toDouble(), 1.0);
}

TEST_F(SessionProcessorTest, MissingSessionFailsWithCoresMessage) {
  SessionProcessor processor;
  QSignalSpy failed(&processor, &SessionProcessor::failed);
  const QString missing = qpath(tmp_.path() / "no_such_session");
  ASSERT_TRUE(processor.start(missing));
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_EQ(failed.first().at(0).toString(), missing);
  EXPECT_TRUE(failed.first().at(1).toString().contains(QStringLiteral("no_such_session")))
      << failed.first().at(1).toString().toStdString();
  EXPECT_FALSE(processor.busy());
}

TEST_F(SessionProcessorTest, DestroyingWhileBusyWaitsForTheRun) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 8, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  {
    SessionProcessor processor;
    ASSERT_TRUE(processor.start(qpath(dir)));
  }  // cancels and joins: no crash, no thread left behind
  SUCCEED();
}

}  // namespace
}  // namespace phenoarm::ui
