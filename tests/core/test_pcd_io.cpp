// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pcd_io.h"

#include <gtest/gtest.h>
#include <pcl/io/lzf.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;

const float kNaN = std::numeric_limits<float>::quiet_NaN();

using phenoarm::testing::TempDir;

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class T>
void appendRaw(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

std::string pcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      const std::string& counts, unsigned width, unsigned height, unsigned points,
                      const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
         counts + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

std::string viewHeader(unsigned width, unsigned height, const std::string& data) {
  return pcdHeader("x y z amplitude confidence", "4 4 4 4 4", "F F F F F", "1 1 1 1 1", width,
                   height, width * height, data);
}

// An organised 176 x 144 frame like the SR4000's, with about a tenth of the pixels invalid.
Cloud makeFrame(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Cloud cloud;
  cloud.width = 176;
  cloud.height = 144;
  cloud.points.resize(176 * 144);
  for (TofPoint& p : cloud.points) {
    const bool valid = unit(rng) > 0.1f;
    p.x = valid ? coord(rng) : kNaN;
    p.y = valid ? coord(rng) : kNaN;
    p.z = valid ? 0.3f + unit(rng) : kNaN;
    p.amplitude = 1000.0f * unit(rng);
    p.confidence = valid ? unit(rng) : 0.0f;
  }
  return cloud;
}

// Bitwise equality, so NaN == NaN and -0 != +0: a round trip must not touch a single bit.
bool sameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expectSameCloud(const Cloud& a, const Cloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const TofPoint& p = a.points[i];
    const TofPoint& q = b.points[i];
    ASSERT_TRUE(sameBits(p.x, q.x) && sameBits(p.y, q.y) && sameBits(p.z, q.z) &&
                sameBits(p.amplitude, q.amplitude) && sameBits(p.confidence, q.confidence))
        << "point " << i;
  }
}

void expectErrorMentions(const Error& e, const fs::path& file, const std::string& problem) {
  EXPECT_EQ(e.code, ErrorCode::InvalidInput) << e.message;
  EXPECT_NE(e.message.find(file.string()), std::string::npos) << e.message;
  EXPECT_NE(e.message.find(problem), std::string::npos) << e.message;
}

// LZF as literal runs only (a control byte n - 1 < 32, then n bytes): valid LZF that any
// decoder must accept, built without the compressor under test.
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += static_cast<char>(n - 1);
    out += raw.substr(i, n);
  }
  return out;
}

// binary_compressed payload: the fields one after the other (struct of arrays), then LZF.
std::string compressedView(const Cloud& cloud, bool use_pcl_compressor) {
  std::string soa;
  for (int f = 0; f < 5; ++f) {
    for (const TofPoint& p : cloud.points) {
      const float v[5] = {p.x, p.y, p.z, p.amplitude, p.confidence};
      appendRaw(soa, v[f]);
    }
  }
  std::string packed;
  if (use_pcl_compressor) {
    packed.resize(soa.size() * 2 + 64);
    const unsigned n = pcl::lzfCompress(soa.data(), static_cast<unsigned>(soa.size()),
                                        packed.data(), static_cast<unsigned>(packed.size()));
    packed.resize(n);
  } else {
    packed = lzfLiterals(soa);
  }
  std::string out = viewHeader(cloud.width, cloud.height, "binary_compressed");
  appendRaw(out, static_cast<std::uint32_t>(packed.size()));
  appendRaw(out, static_cast<std::uint32_t>(soa.size()));
  return out + packed;
}

TEST(ViewPcd, OrganisedFrameRoundTripsBitExactAndRewritesByteIdentical) {
  TempDir tmp;
  const Cloud frame = makeFrame(7);
  const fs::path a = tmp.path() / "views" / "view_00.pcd";
  ASSERT_TRUE(writeViewPcd(a, frame).ok());
  auto back = readViewPcd(a);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->has_amplitude);
  expectSameCloud(frame, *back);
  const fs::path b = tmp.path() / "view_copy.pcd";
  ASSERT_TRUE(writeViewPcd(b, *back).ok());
  EXPECT_EQ(readBytes(a), readBytes(b));
}

TEST(ViewPcd, WritesTheSpecHeaderAndBinaryPayload) {
  TempDir tmp;
  const fs::path file = tmp.path() / "v.pcd";
  ASSERT_TRUE(writeViewPcd(file, makeFrame(1)).ok());
  const std::string expected_header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z amplitude confidence\n"
      "SIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\nWIDTH 176\nHEIGHT 144\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 25344\nDATA binary\n";
  const std::string bytes = readBytes(file);
  EXPECT_EQ(bytes.substr(0, expected_header.size()), expected_header);
  // 176 * 144 = 25344 points of 5 float32 = 20 bytes each.
  EXPECT_EQ(bytes.size(), expected_header.size() + 25344u * 20u);
}

TEST(ViewPcd, NaNPixelsStayNaN) {
  TempDir tmp;
  Cloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.points = {TofPoint{0.1f, 0.2f, 0.3f, 5.0f, 1.0f}, TofPoint{kNaN, kNaN, kNaN, 2.0f, 0.0f}};
  const fs::path file = tmp.path() / "nan.pcd";
  ASSERT_TRUE(writeViewPcd(file, cloud).ok());
  auto back = readViewPcd(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->points[0].valid());
  EXPECT_FALSE(back->points[1].valid());
  EXPECT_TRUE(std::isnan(back->points[1].x) && std::isnan(back->points[1].y) &&
              std::isnan(back->points[1].z));
  EXPECT_EQ(back->points[1].amplitude, 2.0f);
}

TEST(ViewPcd, UnorganisedCloudWithoutAmplitudeKeepsOnlyXyz) {
  TempDir tmp;
  Cloud cloud;
  cloud.width = 3;
  cloud.height = 1;
  cloud.has_amplitude = false;
  cloud.points = {TofPoint{1, 2, 3}, TofPoint{4, 5, 6}, TofPoint{7, 8, 9}};
  const fs::path file = tmp.path() / "xyz.pcd";
  ASSERT_TRUE(writeViewPcd(file, cloud).ok());
  const std::string bytes = readBytes(file);
  EXPECT_NE(bytes.find("FIELDS x y z\n"), std::string::npos);
  auto back = readViewPcd(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->has_amplitude);
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ(back->points[2].z, 9.0f);
  // No confidence field: the sensor's points are taken at full confidence.
  EXPECT_EQ(back->points[2].confidence, 1.0f);
}

TEST(ViewPcd, ReadsAsciiWithCommentsNaNAndCrLf) {
  TempDir tmp;
  const fs::path file = tmp.path() / "ascii.pcd";
  writeBytes(file, "# written by hand\n" + viewHeader(2, 2, "ascii") +
                       "0.1 0.2 0.3 100 1\r\n"
                       "nan nan nan 0 0\n"
                       "\n"
                       "-1.5 2.25 3e-1 7 0.5\n"
                       "1 2 3 4 0");
  auto cloud = readViewPcd(file);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->width, 2u);
  EXPECT_EQ(cloud->height, 2u);
  EXPECT_EQ(cloud->at(0, 0).x, 0.1f);
  EXPECT_EQ(cloud->at(0, 0).amplitude, 100.0f);
  EXPECT_FALSE(cloud->at(1, 0).valid());
  // Row 1, column 0 is the third data line.
  EXPECT_EQ(cloud->at(0, 1).x, -1.5f);
  EXPECT_EQ(cloud->at(0, 1).z, 0.3f);
  EXPECT_EQ(cloud->at(0, 1).confidence, 0.5f);
  EXPECT_EQ(cloud->at(1, 1).amplitude, 4.0f);
}

TEST(ViewPcd, ReadsFieldsInAnyOrderAndSkipsUnknownOnes) {
  TempDir tmp;
  const fs::path file = tmp.path() / "mixed.pcd";
  // rgb (U4) and a 3-count normal field come between the coordinates; no amplitude.
  writeBytes(
      file, pcdHeader("rgb x z normal y", "4 4 4 4 4", "U F F F F", "1 1 1 3 1", 2, 1, 2, "ascii") +
                "4278190335 1.5 3.5 0 0 1 2.5\n"
                "0 -1 -3 1 0 0 -2\n");
  auto cloud = readViewPcd(file);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_FALSE(cloud->has_amplitude);
  EXPECT_EQ(cloud->points[0].x, 1.5f);
  EXPECT_EQ(cloud->points[0].y, 2.5f);
  EXPECT_EQ(cloud->points[0].z, 3.5f);
  EXPECT_EQ(cloud->points[1].y, -2.0f);
}

TEST(ViewPcd, ReadsBinaryWithAnExtraOneByteField) {
  TempDir tmp;
  const fs::path file = tmp.path() / "extra.pcd";
  // Records of 13 bytes (x y z float32, intensity uint8): unaligned, so the strided path runs.
  std::string bytes =
      pcdHeader("x y z intensity", "4 4 4 1", "F F F U", "1 1 1 1", 2, 1, 2, "binary");
  for (int i = 0; i < 2; ++i) {
    appendRaw(bytes, 1.0f + i);
    appendRaw(bytes, 2.0f + i);
    appendRaw(bytes, 3.0f + i);
    appendRaw(bytes, static_cast<std::uint8_t>(200 + i));
  }
  writeBytes(file, bytes);
  auto cloud = readViewPcd(file);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->points[1].x, 2.0f);
  EXPECT_EQ(cloud->points[1].y, 3.0f);
  EXPECT_EQ(cloud->points[1].z, 4.0f);
}

TEST(ViewPcd, ReadsHandBuiltBinaryCompressed) {
  TempDir tmp;
  Cloud cloud;
  cloud.width = 3;
  cloud.height = 1;
  cloud.points = {TofPoint{0.1f, 0.2f, 0.3f, 10, 1}, TofPoint{kNaN, kNaN, kNaN, 0, 0},
                  TofPoint{1, 2, 3, 4, 0.5f}};
  const fs::path file = tmp.path() / "c.pcd";
  writeBytes(file, compressedView(cloud, false));
  auto back = readViewPcd(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSameCloud(cloud, *back);
}

TEST(ViewPcd, ReadsOrganisedBinaryCompressedFromPclCompressor) {
  TempDir tmp;
  const Cloud frame = makeFrame(3);
  const fs::path file = tmp.path() / "c.pcd";
  writeBytes(file, compressedView(frame, true));
  auto back = readViewPcd(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSameCloud(frame, *back);
}

TEST(ViewPcd, MissingFileIsNotFoundNamingTheFile) {
  TempDir tmp;
  const fs::path file = tmp.path() / "nope.pcd";
  auto cloud = readViewPcd(file);
  ASSERT_FALSE(cloud.ok());
  EXPECT_EQ(cloud.error().code, ErrorCode::NotFound);
  EXPECT_NE(cloud.error().message.find(file.string()), std::string::npos);
}

// Each malformed file must give InvalidInput naming the file and the problem, never a crash.
struct BadFile {
  const char* name;
  std::string bytes;
  const char* must_mention;
};

TEST(ViewPcd, RejectsMalformedFiles) {
  TempDir tmp;
  std::string good_binary = viewHeader(2, 1, "binary");
  for (int i = 0; i < 10; ++i) appendRaw(good_binary, 1.0f);
  const std::string compressed = compressedView(makeFrame(5), true);
  std::string bad_lzf = viewHeader(1, 1, "binary_compressed");
  appendRaw(bad_lzf, std::uint32_t{3});
  appendRaw(bad_lzf, std::uint32_t{20});
  bad_lzf += std::string("\x20\xff\xff", 3);  // a back reference before the start of the output
  std::string lying_size = viewHeader(1, 1, "binary_compressed");
  appendRaw(lying_size, std::uint32_t{21});
  appendRaw(lying_size, std::uint32_t{24});  // one point of 20 bytes cannot decompress to 24
  lying_size += lzfLiterals(std::string(24, '\0'));
  std::string wh_points = viewHeader(2, 2, "binary");
  wh_points.replace(wh_points.find("POINTS 4"), 8, "POINTS 3");

  const BadFile cases[] = {
      {"unknown_data", viewHeader(1, 1, "binary_lzma") + std::string(20, '\0'),
       "unknown DATA kind"},
      {"no_z", pcdHeader("x y amplitude", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n",
       "field 'z' missing"},
      {"x_uint", pcdHeader("x y z", "4 4 4", "U F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n",
       "field 'x' is TYPE U SIZE 4"},
      {"x_double", pcdHeader("x y z", "8 4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n",
       "field 'x' is TYPE F SIZE 8"},
      {"y_count2", pcdHeader("x y z", "4 4 4", "F F F", "1 2 1", 1, 1, 1, "ascii") + "1 2 2 3\n",
       "COUNT 2"},
      {"size_list_short", pcdHeader("x y z", "4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n",
       "but SIZE has 2"},
      {"wh_points", wh_points, "WIDTH 2 x HEIGHT 2 = 4 but POINTS is 3"},
      {"truncated_binary", good_binary.substr(0, good_binary.size() - 1), "truncated"},
      {"truncated_compressed", compressed.substr(0, compressed.size() - 10), "truncated"},
      {"corrupt_lzf", bad_lzf, "corrupt"},
      {"lying_size", lying_size, "uncompressed size 24"},
      {"ascii_bad_number", viewHeader(1, 1, "ascii") + "1 2 abc 4 5\n", "field 'z' value \"abc\""},
      {"ascii_few_values", viewHeader(1, 1, "ascii") + "10 20 30 40\n",
       "expected 5 values, found 4"},
      {"ascii_too_short", viewHeader(1, 1, "ascii") + "1 2 3 4\n", "too short for POINTS 1"},
      {"ascii_few_lines",
       viewHeader(1, 3, "ascii") + "1 2 3 4 5\n1 2 3 4 5\n" + std::string(40, ' '),
       "2 data lines, POINTS says 3"},
      {"ascii_extra_lines", viewHeader(1, 1, "ascii") + "1 2 3 4 5\n1 2 3 4 5\n",
       "more data lines"},
      {"garbage_text", "hello world\nthis is not a point cloud\n", "unexpected header line"},
      {"garbage_binary", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16),
       "unexpected header line"},
      {"empty", "", "without a DATA line"},
      {"no_data_line", "VERSION 0.7\nFIELDS x y z\n", "without a DATA line"},
      {"bad_width", "VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nWIDTH -3\nHEIGHT 1\nDATA ascii\n",
       "WIDTH needs one unsigned number"},
      {"bad_type", pcdHeader("x y z", "4 4 4", "F Q F", "1 1 1", 1, 1, 1, "ascii"),
       "TYPE value \"Q\""},
      {"huge_points",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967295\nHEIGHT 4294967295\nDATA binary\n",
       "implausibly large"},
  };
  for (const BadFile& c : cases) {
    const fs::path file = tmp.path() / (std::string(c.name) + ".pcd");
    writeBytes(file, c.bytes);
    auto cloud = readViewPcd(file);
    ASSERT_FALSE(cloud.ok()) << c.name;
    SCOPED_TRACE(c.name);
    expectErrorMentions(cloud.error(), file, c.must_mention);
  }
}

TEST(ViewPcd, WriterCreatesFoldersAndLeavesNoTemporaryFile) {
  TempDir tmp;
  const fs::path file = tmp.path() / "a" / "b" / "view.pcd";
  ASSERT_TRUE(writeViewPcd(file, makeFrame(2)).ok());
  // Overwriting goes through a temporary file too; afterwards only the target is there.
  ASSERT_TRUE(writeViewPcd(file, makeFrame(3)).ok());
  std::vector<fs::path> entries(fs::directory_iterator(file.parent_path()),
                                fs::directory_iterator());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].filename(), "view.pcd");
}

TEST(ViewPcd, WriterRejectsPointCountThatDisagreesWithSize) {
  TempDir tmp;
  Cloud cloud = makeFrame(2);
  cloud.points.pop_back();
  const fs::path file = tmp.path() / "bad.pcd";
  auto st = writeViewPcd(file, cloud);
  ASSERT_FALSE(st.ok());
  expectErrorMentions(st.error(), file, "does not match 25343 points");
  EXPECT_FALSE(fs::exists(file));
}

TEST(LabelPcd, RoundTripsAndRewritesByteIdentical) {
  TempDir tmp;
  LabelImage labels;
  labels.width = 176;
  labels.height = 144;
  for (std::uint32_t i = 0; i < 176 * 144; ++i)
    labels.labels.push_back(i % 7 == 0 ? leafLabel(int(i % 5)) : i % 2);
  const fs::path a = tmp.path() / "truth" / "view_00_labels.pcd";
  ASSERT_TRUE(writeLabelPcd(a, labels).ok());
  EXPECT_NE(readBytes(a).find("FIELDS label\nSIZE 4\nTYPE U\nCOUNT 1\n"), std::string::npos);
  auto back = readLabelPcd(a);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->width, 176u);
  EXPECT_EQ(back->height, 144u);
  EXPECT_EQ(back->labels, labels.labels);
  const fs::path b = tmp.path() / "copy.pcd";
  ASSERT_TRUE(writeLabelPcd(b, *back).ok());
  EXPECT_EQ(readBytes(a), readBytes(b));
}

TEST(LabelPcd, RejectsFloatLabelsAndMissingLabelField) {
  TempDir tmp;
  const fs::path f1 = tmp.path() / "float.pcd";
  writeBytes(f1, pcdHeader("label", "4", "F", "1", 1, 1, 1, "ascii") + "1.0\n");
  auto a = readLabelPcd(f1);
  ASSERT_FALSE(a.ok());
  expectErrorMentions(a.error(), f1, "field 'label' is TYPE F SIZE 4");
  const fs::path f2 = tmp.path() / "nolabel.pcd";
  writeBytes(f2, pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, 1, "ascii") + "1 2 3\n");
  auto b = readLabelPcd(f2);
  ASSERT_FALSE(b.ok());
  expectErrorMentions(b.error(), f2, "field 'label' missing");
}

TEST(LabelledCloudPcd, RoundTripsBinary) {
  TempDir tmp;
  LabelledCloud cloud = {
      {0.1f, 0.2f, 0.3f, kLabelStem}, {1, 2, 3, leafLabel(3)}, {kNaN, 0, 0, kLabelBackground}};
  const fs::path file = tmp.path() / "results" / "segmented.pcd";
  ASSERT_TRUE(writeLabelledCloudPcd(file, cloud).ok());
  EXPECT_NE(readBytes(file).find("FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\n"),
            std::string::npos);
  auto back = readLabelledCloudPcd(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ((*back)[1].label, 103u);  // leaf 3 is 100 + 3
  EXPECT_EQ((*back)[1].y, 2.0f);
  EXPECT_TRUE(std::isnan((*back)[2].x));
}

TEST(LabelledCloudPcd, ReadsAsciiInOtherFieldOrder) {
  TempDir tmp;
  const fs::path file = tmp.path() / "seg.pcd";
  writeBytes(file, pcdHeader("label x y z", "4 4 4 4", "U F F F", "1 1 1 1", 2, 1, 2, "ascii") +
                       "101 1 2 3\n1 4 5 6\n");
  auto cloud = readLabelledCloudPcd(file);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ((*cloud)[0].label, 101u);
  EXPECT_EQ((*cloud)[0].z, 3.0f);
  EXPECT_EQ((*cloud)[1].label, 1u);
  EXPECT_EQ((*cloud)[1].x, 4.0f);
}

}  // namespace
}  // namespace phenoarm::core
