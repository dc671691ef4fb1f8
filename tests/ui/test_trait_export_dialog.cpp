// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/trait_export_dialog.h"

#include <QCheckBox>
#include <QDateEdit>
#include <QLineEdit>

#include <gtest/gtest.h>

#include "core/file_io.h"
#include "core/session.h"
#include "core/trait_table.h"
#include "core/traits_io.h"
#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

class TraitExportDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
    // Two processed plants recorded in a database (simulated on 2026-12-14).
    for (std::uint64_t seed : {11u, 12u}) {
      std::string error;
      const fs::path dir = test::simulatedSession(tmp_.path() / "sessions", seed, true, error);
      ASSERT_FALSE(dir.empty()) << error;
      sessions_.push_back(dir);
    }
    auto store = core::TraitStore::open(database());
    ASSERT_TRUE(store) << store.error().message;
    for (const fs::path& dir : sessions_) ASSERT_TRUE(store->importSession(dir)) << dir;
  }

  fs::path database() const { return tmp_.path() / "traits.sqlite"; }
  QString qstr(const fs::path& p) const { return QString::fromStdString(p.string()); }

  /// The table rows (with header) the CSV at `path` holds.
  static std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
    auto text = core::readWholeFile(path);
    EXPECT_TRUE(text) << path;
    auto rows = core::parseCsv(text ? *text : std::string());
    EXPECT_TRUE(rows);
    return rows ? *rows : std::vector<std::vector<std::string>>{};
  }

  test::TempDir tmp_{"export_dialog"};
  std::vector<fs::path> sessions_;
};

TEST_F(TraitExportDialogTest, ExportsOnlyTheChosenPlant) {
  auto manifest = core::readSessionManifest(sessions_[1]);
  auto traits = core::readTraits(sessions_[1]);
  ASSERT_TRUE(manifest && traits);
  TraitExportDialog dialog(qstr(database()));
  dialog.plantEdit()->setText(QString::fromStdString(manifest->plant.id));
  const fs::path out = tmp_.path() / "plant.csv";
  dialog.fileEdit()->setText(qstr(out));
  dialog.exportNow();
  EXPECT_EQ(dialog.result(), QDialog::Accepted) << dialog.outcome().toStdString();
  std::vector<std::vector<std::string>> expected{core::traitTableColumns()};
  for (auto& row : core::traitTableRows(*manifest, *traits)) expected.push_back(row);
  EXPECT_EQ(readCsv(out), expected);
}

TEST_F(TraitExportDialogTest, ADateRangeWithoutScansWritesOnlyTheHeaderAndStaysOpen) {
  TraitExportDialog dialog(qstr(database()));
  dialog.fromCheck()->setChecked(true);
  dialog.fromEdit()->setDate(QDate(2027, 1, 1));  // after the sessions' 2026-12-14
  const fs::path out = tmp_.path() / "none.csv";
  dialog.fileEdit()->setText(qstr(out));
  ASSERT_TRUE(dialog.selection().from_date.has_value());
  EXPECT_EQ(*dialog.selection().from_date, "2027-01-01");
  dialog.exportNow();
  EXPECT_NE(dialog.result(), QDialog::Accepted);
  EXPECT_TRUE(dialog.outcome().contains(QStringLiteral("No stored session"))) << dialog.outcome().toStdString();
  EXPECT_EQ(readCsv(out).size(), 1u);
}

TEST_F(TraitExportDialogTest, WholeDatabaseAndMissingFileName) {
  const fs::path out = tmp_.path() / "all.csv";
  auto rows = exportTraitTable(qstr(database()), {}, qstr(out));
  ASSERT_TRUE(rows) << rows.error().message;
  std::size_t expected = 0;
  for (const fs::path& dir : sessions_)
    expected += core::traitTableRows(*core::readSessionManifest(dir), *core::readTraits(dir)).size();
  EXPECT_EQ(static_cast<std::size_t>(*rows), expected);
  EXPECT_EQ(readCsv(out).size(), expected + 1);

  TraitExportDialog dialog(qstr(database()));
  dialog.fileEdit()->clear();
  dialog.exportNow();
  EXPECT_TRUE(dialog.outcome().startsWith(QStringLiteral("Not exported"))) << dialog.outcome().toStdString();
}

}  // namespace
}  // namespace phenoarm::ui
