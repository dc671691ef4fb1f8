// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/traits_io.h"

#include <gtest/gtest.h>

#include "core/file_io.h"
#include "core/session_diagnosis.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

using phenoarm::testing::TempDir;

TraitsDocument sampleDocument() {
  TraitsDocument doc;
  doc.session_id = "2026-12-14T10-03-22Z_11A";
  doc.plant_id = "11A";
  doc.software = "phenoarm test";
  doc.parameters = {{"outlier_k", 10}};
  doc.traits.leaf_count = 2;
  doc.traits.stem_height_m = 0.112;
  doc.traits.plant_height_m = 0.41;
  doc.traits.soil_height_m = 0.14;
  LeafTraits leaf;
  leaf.index = 1;
  leaf.length_m = 0.18;
  leaf.width_m = 0.022;
  leaf.area_m2 = 0.0029;
  leaf.inclination_rad = 0.5;
  leaf.azimuth_rad = -1.2;
  leaf.points = 812;
  leaf.base_base = {0.8, 0.0, 0.2};
  leaf.tip_base = {0.9, 0.05, 0.25};
  leaf.center_base = {0.85, 0.02, 0.26};
  leaf.center_normal_base = Eigen::Vector3d(0, 0, 1);
  leaf.skeleton_base = {{0.8, 0.0, 0.2}, {0.85, 0.02, 0.26}, {0.9, 0.05, 0.25}};
  doc.traits.leaves.push_back(leaf);
  LeafTraits unmeasured;  // a leaf seen too little to measure: every trait null
  unmeasured.index = 2;
  unmeasured.whorl = true;
  doc.traits.leaves.push_back(unmeasured);
  doc.traits.warnings = {"stem diameter: too few stem points"};
  doc.points_raw = 76032;
  doc.points_kept = 9000;
  doc.timing_ms = {{"total", 7.5}, {"merge", 0.4}};
  return doc;
}

TEST(TraitsIo, RoundTripKeepsValuesAndNulls) {
  TempDir tmp("traits");
  const TraitsDocument doc = sampleDocument();
  ASSERT_TRUE(writeTraits(tmp.path(), doc).ok());
  auto back = readTraits(tmp.path());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->session_id, doc.session_id);
  EXPECT_EQ(back->traits.leaf_count, 2);
  EXPECT_NEAR(*back->traits.stem_height_m, 0.112, 1e-12);
  EXPECT_FALSE(back->traits.stem_diameter_m.has_value());  // null stays null, never zero
  ASSERT_EQ(back->traits.leaves.size(), 2u);
  EXPECT_NEAR(*back->traits.leaves[0].length_m, 0.18, 1e-12);
  EXPECT_NEAR(*back->traits.leaves[0].azimuth_rad, -1.2, 1e-12);
  EXPECT_EQ(back->traits.leaves[0].skeleton_base.size(), 3u);
  EXPECT_FALSE(back->traits.leaves[1].length_m.has_value());
  EXPECT_FALSE(back->traits.leaves[1].center_normal_base.has_value());
  EXPECT_FALSE(back->traits.leaves[0].whorl);
  EXPECT_TRUE(back->traits.leaves[1].whorl);
  EXPECT_EQ(back->traits.warnings, doc.traits.warnings);
  EXPECT_EQ(back->points_raw, 76032u);
  EXPECT_DOUBLE_EQ(back->timing_ms.at("total"), 7.5);
  EXPECT_EQ(back->parameters.at("outlier_k"), 10);
}

TEST(TraitsIo, FileUsesTheSpecUnits) {
  const std::string text = serializeTraits(sampleDocument());
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("schema"), "phenoarm.traits/1");
  // 0.112 m is 112 mm; 0.0029 m2 is 2900 mm2; 0.5 rad is 28.6479 deg.
  EXPECT_NEAR(j.at("plant").at("stem_height_mm").get<double>(), 112.0, 1e-9);
  EXPECT_TRUE(j.at("plant").at("stem_diameter_mm").is_null());
  EXPECT_NEAR(j.at("leaves")[0].at("area_mm2").get<double>(), 2900.0, 1e-9);
  EXPECT_NEAR(j.at("leaves")[0].at("inclination_deg").get<double>(), 28.64788975654116, 1e-9);
  EXPECT_TRUE(j.at("leaves")[1].at("length_mm").is_null());
  // "whorl" is an extra key, written on the whorl leaf only.
  EXPECT_FALSE(j.at("leaves")[0].contains("whorl"));
  EXPECT_EQ(j.at("leaves")[1].at("whorl"), true);
  EXPECT_EQ(j.at("diagnosis").at("call"), "not_run");
}

TEST(TraitsIo, BadInputIsAnErrorNamingTheFile) {
  auto bad_json = parseTraits("{\"schema\": ", "/x/results/traits.json");
  ASSERT_FALSE(bad_json.ok());
  EXPECT_NE(bad_json.error().message.find("/x/results/traits.json"), std::string::npos);
  auto newer = parseTraits(R"({"schema": "phenoarm.traits/2", "plant": {"leaf_count": 1}})", "t.json");
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.error().code, ErrorCode::Unsupported);
  auto wrong_type = parseTraits(R"({"schema": "phenoarm.traits/1", "plant": {"leaf_count": 1},
                                    "leaves": [{"index": 1, "length_mm": "long"}]})",
                                "t.json");
  ASSERT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.error().message.find("leaves[0].length_mm"), std::string::npos);
  TempDir tmp("traits");
  auto missing = readTraits(tmp.path());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
}

TEST(TraitsIo, DiagnosisBlockAsDiagnoseWritesItReadsBackAndSurvivesARewrite) {
  TempDir tmp("traits_diag");
  ASSERT_TRUE(writeTraits(tmp.path(), sampleDocument()).ok());
  auto fresh = readTraits(tmp.path());
  ASSERT_TRUE(fresh.ok()) << fresh.error().message;
  EXPECT_EQ(fresh->diagnosis.call, "not_run");  // processed, not diagnosed
  EXPECT_FALSE(fresh->diagnosis.infected_probability.has_value());

  // What 'phenoarm-cli diagnose' records: one leaf diagnosed (from its colour alone, too
  // narrow for a texture window), one image without a leaf.
  SessionDiagnosis d;
  d.infected_probability = 0.8126;
  d.call = "positive";
  d.per_leaf = {{"images/leaf_01.png", 1, 0.8754, "", true}, {"images/leaf_02.png", 2, std::nullopt, "no leaf"}};
  d.leaves_diagnosed = 1;
  ASSERT_TRUE(writeDiagnosisBlock(tmp.path(), d, 0.1).ok());
  const auto written = nlohmann::json::parse(*readWholeFile(tmp.path() / "results" / "traits.json"));
  auto back = readTraits(tmp.path());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->diagnosis.call, "positive");
  EXPECT_EQ(back->diagnosis.infected_probability, std::optional<double>(0.8126));
  ASSERT_EQ(back->diagnosis.per_leaf.size(), 2u);
  EXPECT_EQ(back->diagnosis.per_leaf[0].leaf_index, std::optional<int>(1));
  EXPECT_EQ(back->diagnosis.per_leaf[0].call, "positive");  // 0.8754 > 0.5 + 0.1
  EXPECT_EQ(back->diagnosis.per_leaf[0].leaf_colour_only, std::optional<bool>(true));
  EXPECT_EQ(back->diagnosis.per_leaf[1].leaf_colour_only, std::optional<bool>(false));
  EXPECT_EQ(written.at("diagnosis").at("per_leaf")[0].at("leaf_colour_only"), true);
  EXPECT_FALSE(written.at("diagnosis").at("per_leaf")[1].contains("leaf_colour_only"));
  EXPECT_FALSE(back->diagnosis.per_leaf[1].probability.has_value());
  EXPECT_EQ(back->diagnosis.per_leaf[1].error, "no leaf");
  ASSERT_NE(leafDiagnosis(back->diagnosis, 1), nullptr);
  EXPECT_EQ(leafDiagnosis(back->diagnosis, 2), nullptr);  // imaged, not diagnosed
  EXPECT_EQ(leafDiagnosis(back->diagnosis, 3), nullptr);  // not imaged

  // Read and written again (as the leaf imaging does with the traits): the block unchanged.
  ASSERT_TRUE(writeTraits(tmp.path(), *back).ok());
  const auto rewritten = nlohmann::json::parse(*readWholeFile(tmp.path() / "results" / "traits.json"));
  EXPECT_EQ(rewritten.at("diagnosis"), written.at("diagnosis"));

  // Older files without the block read as not run; a call that is none is refused, named.
  auto old = parseTraits(R"({"schema": "phenoarm.traits/1", "plant": {"leaf_count": 0}})", "t.json");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->diagnosis.call, "not_run");
  auto bad = parseTraits(R"({"schema": "phenoarm.traits/1", "plant": {"leaf_count": 0},
                             "diagnosis": {"call": "maybe"}})",
                         "t.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("diagnosis.call"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace phenoarm::core
