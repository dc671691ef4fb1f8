// SPDX-License-Identifier: GPL-3.0-or-later
// Replay through the real window: a folder of recorded sessions listed and reprocessed.
#include <filesystem>

#include <QAction>
#include <QSignalSpy>

#include <gtest/gtest.h>

#include "core/trait_store.h"
#include "gui_test_support.h"
#include "ui/main_window.h"
#include "ui/scan_workflow.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

class ReplayWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }
  QString qstr(const fs::path& p) const { return QString::fromStdString(p.string()); }
  test::TempDir tmp_{"replay_window"};
};

TEST_F(ReplayWindowTest, ReprocessesEveryListedSessionAndRecordsEachOnce) {
  const fs::path root = tmp_.path() / "recorded";
  std::vector<fs::path> sessions;
  for (std::uint64_t seed : {21u, 22u}) {
    std::string error;
    sessions.push_back(test::simulatedSession(root, seed, false, error));
    ASSERT_FALSE(sessions.back().empty()) << error;
  }
  fs::create_directories(root / "notes");  // not a session: skipped
  MainWindow window;
  window.setDatabasePath(qstr(tmp_.path() / "traits.sqlite"));
  ASSERT_TRUE(window.openSessionFolder(qstr(root))) << window.lastError().toStdString();
  ASSERT_EQ(window.sessionList().size(), 2);
  EXPECT_EQ(window.sessionDir(), qstr(sessions[0]));

  for (int run = 0; run < 2; ++run) {  // the second run replaces the rows of the first
    QSignalSpy finished(window.workflow(), &ScanWorkflow::finished);
    ASSERT_TRUE(window.reprocessAllAction()->isEnabled());
    window.reprocessAllAction()->trigger();
    ASSERT_TRUE(finished.wait(120000));
    EXPECT_EQ(finished.at(0).at(0).toString(), QString());
    for (const fs::path& dir : sessions) EXPECT_TRUE(fs::exists(dir / "results" / "traits.json")) << dir;
    auto store = core::TraitStore::open(tmp_.path() / "traits.sqlite");
    ASSERT_TRUE(store) << store.error().message;
    EXPECT_EQ(*store->sessionCount(), 2);
  }
}

TEST_F(ReplayWindowTest, AFolderWithoutSessionsIsRefusedWithAReason) {
  fs::create_directories(tmp_.path() / "empty" / "notes");
  MainWindow window;
  EXPECT_FALSE(window.openSessionFolder(qstr(tmp_.path() / "empty")));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("session.json"))) << window.lastError().toStdString();
  EXPECT_TRUE(window.sessionList().isEmpty());
}

}  // namespace
}  // namespace phenoarm::ui
