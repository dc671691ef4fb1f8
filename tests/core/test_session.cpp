// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "core/pcd_io.h"
#include "core/pose.h"

#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using phenoarm::testing::TempDir;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<std::string> folderEntries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

json identity16() {
  return json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
}

// The example of the spec (session-format.md), its placeholders filled with identity
// transforms and zeros.
json specExample() {
  json j = json::parse(R"({
    "schema": "phenoarm.session/1",
    "id": "2026-12-14T10-03-22Z_11A",
    "created": "2026-12-14T10:03:22Z",
    "plant": {"id": "11A", "batch": "1", "treatment": "mock", "days_after_inoculation": 14, "notes": ""},
    "operator": "",
    "devices": {
      "arm": {"model": "RV-3SD", "controller": "CR1D", "backend": "tcp", "address": "192.168.0.10:10001"},
      "tof": {"model": "SR4000", "backend": "sim", "serial": ""},
      "dslr": {"model": "EOS 6D", "backend": "sim"}
    },
    "calibration": {
      "tof_intrinsics": {"width": 176, "height": 144, "fx": 0, "fy": 0, "cx": 0, "cy": 0},
      "dslr_intrinsics": {"width": 0, "height": 0, "fx": 0, "fy": 0, "cx": 0, "cy": 0,
                          "distortion": [0, 0, 0, 0, 0]},
      "source": "dimension method, bracket drawing rev B"
    },
    "workspace": {"table_height_m": 0.0, "crop_min_base": [0, 0, 0], "crop_max_base": [0, 0, 0]},
    "views": [
      {"file": "views/view_00.pcd",
       "controller_pose": "X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00",
       "time": "2026-12-14T10:03:25.120Z"}
    ],
    "images": [
      {"file": "images/leaf_00.jpg", "leaf_index": 3, "purpose": "diagnosis", "time": "2026-12-14T10:04:02.500Z"}
    ]
  })");
  for (const char* key : {"T_flange_tof", "T_flange_dslr", "T_flange_gripper"})
    j["calibration"][key] = identity16();
  j["views"][0]["T_base_flange"] = identity16();
  j["images"][0]["T_base_flange"] = identity16();
  return j;
}

SessionManifest makeManifest() {
  SessionManifest m;
  m.id = "2026-12-14T10-03-22Z_11A";
  m.created = "2026-12-14T10:03:22Z";
  m.plant.id = "11A";
  m.plant.batch = "1";
  m.plant.treatment = "inoculated";
  m.plant.days_after_inoculation = 14;
  m.plant.notes = "leaf 3 torn; \"quoted\" and ünïcode";
  m.operator_name = "J. Doe";
  m.devices["arm"] = {{"model", "RV-3SD"},
                      {"controller", "CR1D"},
                      {"backend", "tcp"},
                      {"address", "192.168.0.10:10001"}};
  m.devices["tof"] = {{"model", "SR4000"}, {"backend", "sim"}, {"serial", "4000123"}};
  m.calibration.T_flange_tof = poseFromController({12.5, -3.25, 61.0, 0.5, -1.25, 90.0});
  m.calibration.T_flange_dslr = poseFromController({-40.0, 0.0, 55.0, 0.0, 0.0, -90.0});
  m.calibration.T_flange_gripper = poseFromController({0.0, 0.0, 120.0, 0.0, 0.0, 0.0});
  m.calibration.tof_intrinsics.width = 176;
  m.calibration.tof_intrinsics.height = 144;
  m.calibration.dslr_intrinsics = {
      5472, 3648, 4800.5, 4801.25, 2736.1, 1824.9, {-0.11, 0.021, 1e-4, -2e-4, 0.0}};
  m.calibration.source = "hand-eye, 2026-12-01";
  m.workspace.table_height_m = 0.052;
  m.workspace.crop_min_base = Eigen::Vector3d(0.3, -0.3, 0.0);
  m.workspace.crop_max_base = Eigen::Vector3d(0.8, 0.3, 0.9);
  for (int i = 0; i < 3; ++i) {
    ViewRecord v;
    v.file = "views/view_0" + std::to_string(i) + ".pcd";
    const ControllerPose p{550.0 + i, -300.0 + 7 * i, 400.0, 180.0, 10.0 * i, 90.0 - 33.3 * i};
    v.controller_pose = formatControllerPoseString(p);
    v.T_base_flange = poseFromController(p);
    v.time = "2026-12-14T10:03:2" + std::to_string(5 + i) + ".120Z";
    m.views.push_back(v);
  }
  ImageRecord diag;
  diag.file = "images/leaf_00.jpg";
  diag.T_base_flange = poseFromController({500, 0, 300, 170, 5, 0});
  diag.leaf_index = 3;
  diag.purpose = "diagnosis";
  diag.time = "2026-12-14T10:04:02.500Z";
  m.images.push_back(diag);
  ImageRecord overview = diag;
  overview.file = "images/overview.jpg";
  overview.leaf_index.reset();
  overview.purpose = "overview";
  m.images.push_back(overview);
  return m;
}

void expectSameIntrinsics(const Intrinsics& a, const Intrinsics& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.cy, b.cy);
  EXPECT_EQ(a.distortion, b.distortion);
}

// Exact equality throughout: JSON numbers are written with enough digits to read back the same
// double, so nothing may drift.
void expectSameManifest(const SessionManifest& a, const SessionManifest& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.created, b.created);
  EXPECT_EQ(a.plant.id, b.plant.id);
  EXPECT_EQ(a.plant.batch, b.plant.batch);
  EXPECT_EQ(a.plant.treatment, b.plant.treatment);
  EXPECT_EQ(a.plant.days_after_inoculation, b.plant.days_after_inoculation);
  EXPECT_EQ(a.plant.notes, b.plant.notes);
  EXPECT_EQ(a.operator_name, b.operator_name);
  EXPECT_EQ(a.devices, b.devices);
  EXPECT_EQ(a.calibration.T_flange_tof.matrix(), b.calibration.T_flange_tof.matrix());
  EXPECT_EQ(a.calibration.T_flange_dslr.matrix(), b.calibration.T_flange_dslr.matrix());
  EXPECT_EQ(a.calibration.T_flange_gripper.matrix(), b.calibration.T_flange_gripper.matrix());
  expectSameIntrinsics(a.calibration.tof_intrinsics, b.calibration.tof_intrinsics);
  expectSameIntrinsics(a.calibration.dslr_intrinsics, b.calibration.dslr_intrinsics);
  EXPECT_EQ(a.calibration.source, b.calibration.source);
  EXPECT_EQ(a.workspace.table_height_m, b.workspace.table_height_m);
  EXPECT_EQ(a.workspace.crop_min_base, b.workspace.crop_min_base);
  EXPECT_EQ(a.workspace.crop_max_base, b.workspace.crop_max_base);
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    EXPECT_EQ(a.views[i].file, b.views[i].file);
    EXPECT_EQ(a.views[i].T_base_flange.matrix(), b.views[i].T_base_flange.matrix());
    EXPECT_EQ(a.views[i].controller_pose, b.views[i].controller_pose);
    EXPECT_EQ(a.views[i].time, b.views[i].time);
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    EXPECT_EQ(a.images[i].file, b.images[i].file);
    EXPECT_EQ(a.images[i].T_base_flange.matrix(), b.images[i].T_base_flange.matrix());
    EXPECT_EQ(a.images[i].leaf_index, b.images[i].leaf_index);
    EXPECT_EQ(a.images[i].purpose, b.images[i].purpose);
    EXPECT_EQ(a.images[i].time, b.images[i].time);
  }
  EXPECT_EQ(a.extra, b.extra);
}

// Parses `j` and expects a failure whose message names the origin and contains `problem`.
void expectParseError(const json& j, ErrorCode code, const std::string& problem) {
  auto m = parseSessionManifest(j.dump(), "/sessions/s1/session.json");
  ASSERT_FALSE(m.ok()) << problem;
  EXPECT_EQ(m.error().code, code) << m.error().message;
  EXPECT_NE(m.error().message.find("/sessions/s1/session.json: "), std::string::npos)
      << m.error().message;
  EXPECT_NE(m.error().message.find(problem), std::string::npos) << m.error().message;
}

TEST(SessionManifest, RoundTripsThroughTheFileExactly) {
  TempDir tmp;
  const SessionManifest m = makeManifest();
  ASSERT_TRUE(writeSessionManifest(tmp.path(), m).ok());
  // Written atomically: only session.json is left, no temporary file.
  EXPECT_EQ(folderEntries(tmp.path()), std::vector<std::string>{"session.json"});
  json raw = json::parse(readText(tmp.path() / "session.json"));  // throws if not valid JSON
  EXPECT_EQ(raw["schema"], "phenoarm.session/1");
  EXPECT_EQ(raw["views"].size(), 3u);
  EXPECT_TRUE(raw["images"][1]["leaf_index"].is_null());
  auto back = readSessionManifest(tmp.path());
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSameManifest(m, *back);
  // Rewriting what was read gives the same text: nothing is lost or reformatted.
  EXPECT_EQ(serializeSessionManifest(*back), serializeSessionManifest(m));
}

TEST(SessionManifest, WritesKeysInTheSpecOrderWithRowMajorTransforms) {
  const SessionManifest m = makeManifest();
  const std::string text = serializeSessionManifest(m);
  const char* keys[] = {"\"schema\"",   "\"id\"",      "\"created\"",     "\"plant\"",
                        "\"operator\"", "\"devices\"", "\"calibration\"", "\"workspace\"",
                        "\"views\"",    "\"images\""};
  for (std::size_t i = 1; i < std::size(keys); ++i) {
    EXPECT_LT(text.find(keys[i - 1]), text.find(keys[i])) << keys[i];
  }
  // Element 3 of a row-major matrix is the x translation: 550 mm of view 0 is 0.55 m.
  EXPECT_DOUBLE_EQ(json::parse(text)["views"][0]["T_base_flange"][3].get<double>(), 0.55);
}

TEST(SessionManifest, ParsesTheSpecExample) {
  auto m = parseSessionManifest(specExample().dump(2), "example");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->id, "2026-12-14T10-03-22Z_11A");
  EXPECT_EQ(m->plant.days_after_inoculation, 14);
  EXPECT_EQ(m->devices.at("arm").at("address"), "192.168.0.10:10001");
  EXPECT_EQ(m->calibration.tof_intrinsics.width, 176);
  EXPECT_EQ(m->calibration.dslr_intrinsics.distortion.size(), 5u);
  ASSERT_EQ(m->views.size(), 1u);
  EXPECT_EQ(m->views[0].controller_pose, "X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00");
  EXPECT_EQ(m->views[0].time, "2026-12-14T10:03:25.120Z");
  ASSERT_EQ(m->images.size(), 1u);
  EXPECT_EQ(m->images[0].leaf_index, 3);
  EXPECT_TRUE(m->extra.empty());
}

TEST(SessionManifest, PreservesUnknownKeysAtEveryLevel) {
  json j = specExample();
  j["station"] = {{"room", "B12"}, {"lamps", json::array({1, 2})}};
  j["plant"]["pot_size_l"] = 2.5;
  j["calibration"]["board"] = "charuco 7x5";
  j["calibration"]["tof_intrinsics"]["model"] = "pinhole";
  j["workspace"]["note"] = "moved table";
  j["views"][0]["exposure_us"] = 300;
  j["images"][0]["flash"] = true;
  j["devices"]["arm"]["port"] = 10001;
  j["devices"]["gripper"] = {{"model", "RH-707"}};
  auto m = parseSessionManifest(j.dump(), "x");
  ASSERT_TRUE(m.ok()) << m.error().message;
  json out = json::parse(serializeSessionManifest(*m));
  EXPECT_EQ(out["station"], j["station"]);
  EXPECT_EQ(out["plant"]["pot_size_l"], 2.5);
  EXPECT_EQ(out["calibration"]["board"], "charuco 7x5");
  EXPECT_EQ(out["calibration"]["tof_intrinsics"]["model"], "pinhole");
  EXPECT_EQ(out["workspace"]["note"], "moved table");
  EXPECT_EQ(out["views"][0]["exposure_us"], 300);
  EXPECT_EQ(out["images"][0]["flash"], true);
  EXPECT_EQ(out["devices"]["gripper"]["model"], "RH-707");
  // Device entries hold strings (DeviceInfo); a number is kept as its JSON text.
  EXPECT_EQ(out["devices"]["arm"]["port"], "10001");
}

TEST(SessionManifest, RejectsMalformedJsonNamingFileAndPosition) {
  auto m = parseSessionManifest("{\n  \"schema\": \"phenoarm.session/1\",\n  \"id\": \n",
                                "/s/session.json");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(m.error().message.find("/s/session.json: malformed JSON"), std::string::npos)
      << m.error().message;
  EXPECT_NE(m.error().message.find("line 4"), std::string::npos) << m.error().message;
}

TEST(SessionManifest, RejectsMissingOrUnknownSchema) {
  json j = specExample();
  j.erase("schema");
  expectParseError(j, ErrorCode::InvalidInput, "schema: missing");
  j["schema"] = "phenoarm.session/2";
  expectParseError(j, ErrorCode::Unsupported, "written by a newer phenoarm; update");
  j["schema"] = "phenoarm.traits/1";
  expectParseError(j, ErrorCode::InvalidInput, "unknown schema \"phenoarm.traits/1\"");
  j["schema"] = 1;
  expectParseError(j, ErrorCode::InvalidInput, "schema: expected a string");
  expectParseError(json::array({1, 2}), ErrorCode::InvalidInput, "top level must be a JSON object");
}

TEST(SessionManifest, RejectsNonRigidTransformNamingItsPath) {
  json j = specExample();
  j["views"].push_back(j["views"][0]);
  j["views"][1]["T_base_flange"] =
      json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1});  // a mirror
  expectParseError(j, ErrorCode::InvalidInput,
                   "views[1].T_base_flange: not a rigid transform (det = -1");
  j["views"][1]["T_base_flange"] = json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0});
  expectParseError(j, ErrorCode::InvalidInput, "views[1].T_base_flange: expected 16 numbers");
  json k = specExample();
  k["calibration"]["T_flange_tof"][0] = 2.0;
  expectParseError(k, ErrorCode::InvalidInput, "calibration.T_flange_tof: not a rigid transform");
}

TEST(SessionManifest, RejectsWrongTypesAndMissingRequiredFields) {
  struct Case {
    json::json_pointer where;
    json value;  // null means: remove the key
    std::string problem;
  };
  const Case cases[] = {
      {json::json_pointer("/views"), json::object(), "views: expected an array, found object"},
      {json::json_pointer("/views"), nullptr, "views: missing"},
      {json::json_pointer("/id"), 7, "id: expected a string, found number"},
      {json::json_pointer("/plant/days_after_inoculation"), "14",
       "plant.days_after_inoculation: expected a whole"},
      {json::json_pointer("/images/0/leaf_index"), 2.5,
       "images[0].leaf_index: expected a whole number"},
      {json::json_pointer("/calibration/T_flange_tof"), nullptr,
       "calibration.T_flange_tof: missing"},
      {json::json_pointer("/calibration/tof_intrinsics/fx"), "0",
       "calibration.tof_intrinsics.fx: expected a number"},
      {json::json_pointer("/workspace/crop_min_base"), json::array({1, 2}),
       "workspace.crop_min_base: expected [x, y, z]"},
      {json::json_pointer("/views/0/file"), nullptr, "views[0].file: missing"},
      {json::json_pointer("/views/0/file"), "/abs/view.pcd",
       "views[0].file: \"/abs/view.pcd\" must be a path relative"},
      {json::json_pointer("/views/0/file"), "views/../../x.pcd", "must be a path relative"},
      {json::json_pointer("/views/0"), "views/view_00.pcd", "views[0]: expected an object"},
      {json::json_pointer("/devices/arm"), "RV-3SD", "devices.arm: expected an object"},
  };
  for (const Case& c : cases) {
    json j = specExample();
    if (c.value.is_null()) {
      j[c.where.parent_pointer()].erase(c.where.back());
    } else {
      j[c.where] = c.value;
    }
    SCOPED_TRACE(c.problem);
    expectParseError(j, ErrorCode::InvalidInput, c.problem);
  }
}

TEST(SessionManifest, ReadingAFolderWithoutManifestIsNotFound) {
  TempDir tmp;
  auto m = readSessionManifest(tmp.path());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::NotFound);
  EXPECT_NE(m.error().message.find((tmp.path() / "session.json").string()), std::string::npos)
      << m.error().message;
}

TEST(SessionManifest, ReadErrorsNameTheFile) {
  TempDir tmp;
  writeText(tmp.path() / "session.json", "{ not json");
  auto m = readSessionManifest(tmp.path());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find((tmp.path() / "session.json").string() + ": malformed JSON"),
            std::string::npos)
      << m.error().message;
}

Cloud smallView(float z) {
  Cloud c;
  c.width = 2;
  c.height = 2;
  c.points = {TofPoint{0, 0, z, 1, 1}, TofPoint{}, TofPoint{1, 0, z, 2, 1},
              TofPoint{1, 1, z, 3, 0.5f}};
  return c;
}

TEST(LoadSession, ReadsManifestAndEveryViewInOrder) {
  TempDir tmp;
  const SessionManifest m = makeManifest();
  for (std::size_t i = 0; i < m.views.size(); ++i) {
    ASSERT_TRUE(writeViewPcd(tmp.path() / m.views[i].file, smallView(0.5f + float(i))).ok());
  }
  ASSERT_TRUE(writeSessionManifest(tmp.path(), m).ok());
  auto s = loadSession(tmp.path());
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->dir, tmp.path());
  ASSERT_EQ(s->views.size(), 3u);
  // View i was written with z = 0.5 + i, so the order is the manifest's.
  EXPECT_EQ(s->views[2].points[0].z, 2.5f);
  EXPECT_FALSE(s->views[1].points[1].valid());
  expectSameManifest(m, s->manifest);
}

TEST(LoadSession, MissingViewFileIsNotFoundNamingIt) {
  TempDir tmp;
  const SessionManifest m = makeManifest();
  ASSERT_TRUE(writeViewPcd(tmp.path() / m.views[0].file, smallView(1)).ok());
  ASSERT_TRUE(writeViewPcd(tmp.path() / m.views[2].file, smallView(1)).ok());
  ASSERT_TRUE(writeSessionManifest(tmp.path(), m).ok());
  auto s = loadSession(tmp.path());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::NotFound);
  EXPECT_NE(s.error().message.find("view_01.pcd"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("views[1]"), std::string::npos) << s.error().message;
}

TEST(LoadSession, MalformedViewFileIsInvalidInputNamingIt) {
  TempDir tmp;
  const SessionManifest m = makeManifest();
  for (const ViewRecord& v : m.views)
    ASSERT_TRUE(writeViewPcd(tmp.path() / v.file, smallView(1)).ok());
  writeText(tmp.path() / m.views[2].file,
            "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n");
  ASSERT_TRUE(writeSessionManifest(tmp.path(), m).ok());
  auto s = loadSession(tmp.path());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(s.error().message.find("view_02.pcd: field 'z' missing"), std::string::npos)
      << s.error().message;
}

}  // namespace
}  // namespace phenoarm::core
