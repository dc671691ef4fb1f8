// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <random>

#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;

using phenoarm::testing::TempDir;

TEST(FileIo, AtomicWriteCreatesFoldersReplacesAndLeavesNoTemporary) {
  TempDir tmp;
  const fs::path file = tmp.path() / "a" / "b.bin";
  const std::string first("one\0two", 7);  // binary-safe: the NUL must survive
  ASSERT_TRUE(writeFileAtomically(file, first).ok());
  ASSERT_TRUE(writeFileAtomically(file, "second").ok());
  auto text = readWholeFile(file);
  ASSERT_TRUE(text.ok()) << text.error().message;
  EXPECT_EQ(*text, "second");
  ASSERT_TRUE(writeFileAtomically(file, first).ok());
  EXPECT_EQ(*readWholeFile(file), first);
  std::vector<fs::path> entries(fs::directory_iterator(tmp.path() / "a"), fs::directory_iterator());
  ASSERT_EQ(entries.size(), 1u);
}

TEST(FileIo, ReadingMissingFileIsNotFoundAndAFolderIsIo) {
  TempDir tmp;
  auto missing = readWholeFile(tmp.path() / "none.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
  EXPECT_NE(missing.error().message.find("none.txt"), std::string::npos);
  auto folder = readWholeFile(tmp.path());
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.error().code, ErrorCode::Io);
}

TEST(FileIo, WriteOverAFolderFailsWithIoAndCleansUp) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "taken" / "child");
  auto st = writeFileAtomically(tmp.path() / "taken", "x");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::Io);
  EXPECT_NE(st.error().message.find("taken"), std::string::npos);
  // Only the folder that was already there; the temporary file is gone.
  std::vector<fs::path> entries(fs::directory_iterator(tmp.path()), fs::directory_iterator());
  EXPECT_EQ(entries.size(), 1u);
}

}  // namespace
}  // namespace phenoarm::core
