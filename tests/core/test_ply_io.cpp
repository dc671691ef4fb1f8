// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/ply_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using phenoarm::testing::TempDir;

fs::path writeText(const TempDir& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir.path() / name;
  std::ofstream(p) << text;
  return p;
}

const char* kHeader =
    "ply\nformat ascii 1.0\ncomment Author: test\nobj_info made by hand\n"
    "element vertex 3\nproperty double x\nproperty double y\nproperty double z\nend_header\n";

TEST(PlyIo, ReadsAsciiVerticesInFileOrder) {
  TempDir dir("ply");
  const auto path =
      writeText(dir, "a.ply", std::string(kHeader) + "1 2 3\n-4.5 5e-1 6 \r\n7 8 9\n");
  auto pts = readPlyVertices(path);
  ASSERT_TRUE(pts) << pts.error().message;
  ASSERT_EQ(pts->size(), 3u);
  EXPECT_EQ((*pts)[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((*pts)[1], Eigen::Vector3d(-4.5, 0.5, 6));  // trailing space and CR are fine
  EXPECT_EQ((*pts)[2], Eigen::Vector3d(7, 8, 9));
}

TEST(PlyIo, FindsXyzAmongOtherPropertiesAndSkipsEarlierElements) {
  TempDir dir("ply");
  const auto path =
      writeText(dir, "b.ply",
                "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                "element vertex 1\nproperty float nx\nproperty float z\nproperty uchar red\n"
                "property float x\nproperty float y\nend_header\n3 0 1 2\n0.1 30 255 10 20\n");
  auto pts = readPlyVertices(path);
  ASSERT_TRUE(pts) << pts.error().message;
  ASSERT_EQ(pts->size(), 1u);
  EXPECT_EQ((*pts)[0], Eigen::Vector3d(10, 20, 30));
}

TEST(PlyIo, TruncatedFileNamesTheMissingVertices) {
  TempDir dir("ply");
  const auto path = writeText(dir, "t.ply", std::string(kHeader) + "1 2 3\n4 5 6\n");
  auto pts = readPlyVertices(path);
  ASSERT_FALSE(pts);
  EXPECT_EQ(pts.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(pts.error().message.find("2 of 3 vertices"), std::string::npos) << pts.error().message;
  EXPECT_NE(pts.error().message.find("t.ply"), std::string::npos);
}

TEST(PlyIo, ShortOrNonNumericVertexLineIsInvalid) {
  TempDir dir("ply");
  auto a = readPlyVertices(writeText(dir, "s.ply", std::string(kHeader) + "1 2 3\n4 5\n7 8 9\n"));
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("line 11"), std::string::npos) << a.error().message;
  auto b =
      readPlyVertices(writeText(dir, "n.ply", std::string(kHeader) + "1 2 3\n4 5x 6\n7 8 9\n"));
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("\"5x\""), std::string::npos) << b.error().message;
  auto c =
      readPlyVertices(writeText(dir, "nan.ply", std::string(kHeader) + "1 2 3\n4 nan 6\n7 8 9\n"));
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::InvalidInput);
}

TEST(PlyIo, WrongHeadersAreRejectedWithTheReason) {
  TempDir dir("ply");
  auto magic = readPlyVertices(writeText(dir, "m.ply", "plx\nformat ascii 1.0\nend_header\n"));
  ASSERT_FALSE(magic);
  EXPECT_NE(magic.error().message.find("not a PLY file"), std::string::npos);

  auto binary = readPlyVertices(writeText(
      dir, "bin.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n"));
  ASSERT_FALSE(binary);
  EXPECT_EQ(binary.error().code, ErrorCode::Unsupported);

  auto no_end = readPlyVertices(
      writeText(dir, "e.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"));
  ASSERT_FALSE(no_end);
  EXPECT_NE(no_end.error().message.find("end_header"), std::string::npos);

  auto no_z = readPlyVertices(writeText(dir, "z.ply",
                                        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float "
                                        "x\nproperty float y\nend_header\n1 2\n"));
  ASSERT_FALSE(no_z);
  EXPECT_NE(no_z.error().message.find("x, y or z"), std::string::npos);

  auto no_vertex = readPlyVertices(writeText(dir, "v.ply", "ply\nformat ascii 1.0\nend_header\n"));
  ASSERT_FALSE(no_vertex);
  EXPECT_NE(no_vertex.error().message.find("no vertex element"), std::string::npos);

  auto junk = readPlyVertices(
      writeText(dir, "j.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n"));
  ASSERT_FALSE(junk);
  EXPECT_NE(junk.error().message.find("unknown header line"), std::string::npos);
}

TEST(PlyIo, MissingFileIsNotFound) {
  TempDir dir("ply");
  auto r = readPlyVertices(dir.path() / "absent.ply");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace phenoarm::core
