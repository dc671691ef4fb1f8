// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis_model_json.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/haralick_features.h"
#include "devices/dslr/sim_leaf_renderer.h"
#include "tests/support/temp_dir.h"

using phenoarm::core::DiagnosisModel;
using phenoarm::core::diagnosisModelFromJson;
using phenoarm::core::diagnosisModelToJson;

namespace {

// A model whose feature columns are the ones distance-1 texture settings produce.
DiagnosisModel smallModel() {
  DiagnosisModel m;
  m.params.glcm.distances = {1};
  m.params.per_angle_features = false;
  m.params.colour_channel = phenoarm::core::ColourChannel::None;
  m.params.leaf_colour_anomaly = false;
  auto& c = m.classifier;
  c.classes = {"healthy", "infected"};
  for (const auto& n : phenoarm::core::haralickFeatureNames()) c.feature_names.push_back(n + "_d1");
  const std::size_t nf = c.feature_names.size();
  c.prior = {0.25, 0.75};
  c.class_count = {2, 6};
  c.mean = {std::vector<double>(nf, 1.5), std::vector<double>(nf, -2.0)};
  c.variance = {std::vector<double>(nf, 0.5), std::vector<double>(nf, 3.0)};
  c.epsilon = 1e-9;
  m.training_images = 8;
  m.params.windows.side_px = 64;
  m.temperature = 12.5;
  return m;
}

}  // namespace

TEST(DiagnosisModelJson, RoundTripsEverything) {
  const DiagnosisModel m = smallModel();
  const std::string text = diagnosisModelToJson(m);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["schema_version"], DiagnosisModel::kSchemaVersion);
  auto back = diagnosisModelFromJson(text, "model.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->classifier.classes, m.classifier.classes);
  EXPECT_EQ(back->classifier.feature_names, m.classifier.feature_names);
  EXPECT_EQ(back->classifier.mean, m.classifier.mean);
  EXPECT_EQ(back->classifier.variance, m.classifier.variance);
  EXPECT_EQ(back->classifier.prior, m.classifier.prior);
  EXPECT_EQ(back->params.windows.side_px, 64);
  EXPECT_EQ(back->params.glcm.angles_rad, m.params.glcm.angles_rad);
  EXPECT_EQ(back->training_images, 8);
  EXPECT_EQ(back->temperature, 12.5);
  // Same numbers in, same posterior out.
  const std::vector<double> x(m.classifier.feature_names.size(), 0.3);
  EXPECT_EQ(back->classifier.posterior(x), m.classifier.posterior(x));
}

TEST(DiagnosisModelJson, PerAngleColumnsMustMatchTheAngles) {
  DiagnosisModel m = smallModel();
  m.params.per_angle_features = true;
  // Distance-1 names without angles no longer match: 4 angles x 13 features are expected.
  EXPECT_FALSE(diagnosisModelFromJson(diagnosisModelToJson(m), "m").ok());
  m.classifier.feature_names = phenoarm::core::textureDescriptorNames({1}, 4, true);
  const std::size_t nf = m.classifier.feature_names.size();
  m.classifier.mean = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 2.0)};
  m.classifier.variance = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 1.0)};
  auto back = diagnosisModelFromJson(diagnosisModelToJson(m), "m");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->params.per_angle_features);
}

TEST(DiagnosisModelJson, NewerSchemaIsUnsupported) {
  auto j = nlohmann::json::parse(diagnosisModelToJson(smallModel()));
  j["schema_version"] = DiagnosisModel::kSchemaVersion + 1;
  auto r = diagnosisModelFromJson(j.dump(), "model.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, phenoarm::core::ErrorCode::Unsupported);
  EXPECT_NE(r.error().message.find("newer phenoarm"), std::string::npos);
}

TEST(DiagnosisModelJson, InconsistentFilesAreRejected) {
  const auto good = nlohmann::json::parse(diagnosisModelToJson(smallModel()));
  auto j = good;
  j["variance"][1][0] = 0.0;
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
  j = good;
  j["mean"][0].erase(0);
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
  j = good;
  j["texture"]["distances"] = {1, 2};  // would produce twice the feature columns
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
  j = good;
  j.erase("classes");
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
  EXPECT_FALSE(diagnosisModelFromJson("{not json", "m").ok());
}

TEST(DiagnosisModelJson, SavesAndLoads) {
  phenoarm::testing::TempDir dir("model_json");
  ASSERT_TRUE(phenoarm::core::saveDiagnosisModel(dir.path() / "m.json", smallModel()).ok());
  auto back = phenoarm::core::loadDiagnosisModel(dir.path() / "m.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(phenoarm::core::loadDiagnosisModel(dir.path() / "missing.json").ok());
}

TEST(DiagnosisModelJson, ColourChannelRoundTrips) {
  DiagnosisModel m = smallModel();
  m.params.colour_channel = phenoarm::core::ColourChannel::LabA;
  m.params.colour_statistics = true;
  m.classifier.feature_names = phenoarm::core::diagnosisFeatureNames(m.params);
  // 13 grey columns, 13 "lab_a:" ones, mean and std.
  ASSERT_EQ(m.classifier.feature_names.size(), 28u);
  EXPECT_EQ(m.classifier.feature_names[13], "lab_a:" + m.classifier.feature_names[0]);
  EXPECT_EQ(m.classifier.feature_names.back(), "lab_a:std");
  const std::size_t nf = m.classifier.feature_names.size();
  m.classifier.mean = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 2.0)};
  m.classifier.variance = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 4.0)};
  const std::string text = diagnosisModelToJson(m);
  EXPECT_EQ(nlohmann::json::parse(text)["texture"]["colour_channel"], "lab_a");
  auto back = diagnosisModelFromJson(text, "m");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->params.colour_channel, phenoarm::core::ColourChannel::LabA);
  EXPECT_TRUE(back->params.colour_statistics);
  EXPECT_EQ(back->classifier.feature_names, m.classifier.feature_names);
  // Without the statistics the two last columns are not produced: rejected.
  auto j = nlohmann::json::parse(text);
  j["texture"]["colour_statistics"] = false;
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
  j = nlohmann::json::parse(text);
  j["texture"]["colour_channel"] = "infrared";
  auto unknown = diagnosisModelFromJson(j.dump(), "m");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("colour_channel 'infrared'"), std::string::npos);
}

// Files written before the colour channel existed have neither key and are grey-only; a
// colour model whose key was lost is rejected, not read as grey.
TEST(DiagnosisModelJson, FilesWithoutTheColourChannelReadAsGreyOnly) {
  auto j = nlohmann::json::parse(diagnosisModelToJson(smallModel()));
  j["texture"].erase("colour_channel");
  j["texture"].erase("colour_statistics");
  EXPECT_EQ(j["schema_version"], 1);
  auto old = diagnosisModelFromJson(j.dump(), "old.json");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->params.colour_channel, phenoarm::core::ColourChannel::None);

  DiagnosisModel m = smallModel();
  m.params.colour_channel = phenoarm::core::ColourChannel::Greenness;
  m.classifier.feature_names = phenoarm::core::diagnosisFeatureNames(m.params);
  const std::size_t nf = m.classifier.feature_names.size();
  m.classifier.mean = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 2.0)};
  m.classifier.variance = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 1.0)};
  j = nlohmann::json::parse(diagnosisModelToJson(m));
  j["texture"].erase("colour_channel");
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
}

namespace {

// smallModel with `params`' feature columns (means and variances made up).
DiagnosisModel modelFor(const phenoarm::core::DiagnosisParams& params) {
  DiagnosisModel m = smallModel();
  m.params = params;
  m.classifier.feature_names = phenoarm::core::diagnosisFeatureNames(params);
  const std::size_t nf = m.classifier.feature_names.size();
  m.classifier.mean = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 2.0)};
  m.classifier.variance = {std::vector<double>(nf, 1.0), std::vector<double>(nf, 3.0)};
  return m;
}

}  // namespace

TEST(DiagnosisModelJson, LeafFeaturesAndEdgeSplitRoundTrip) {
  phenoarm::core::DiagnosisParams p;
  p.colour_channel = phenoarm::core::ColourChannel::Hue;
  p.leaf_colour_anomaly = true;
  p.segmentation.split_at_edges = true;
  p.segmentation.edge_high = 75;
  const DiagnosisModel m = modelFor(p);
  // The whole-leaf columns come last, after the hue's mean and std.
  ASSERT_EQ(m.classifier.feature_names.back(), "leaf_hue:p99");
  const std::string text = diagnosisModelToJson(m);
  auto back = diagnosisModelFromJson(text, "m");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->params.leaf_colour_anomaly);
  EXPECT_TRUE(back->params.segmentation.split_at_edges);
  EXPECT_EQ(back->params.segmentation.edge_high, 75);
  EXPECT_EQ(back->classifier.feature_names, m.classifier.feature_names);
  // A model with whole-leaf columns whose key was lost is rejected, not misread.
  auto j = nlohmann::json::parse(text);
  j["texture"].erase("leaf_colour_anomaly");
  EXPECT_FALSE(diagnosisModelFromJson(j.dump(), "m").ok());
}

// A file written before the whole-leaf features and the edge split existed (the hue model of
// that time: per-angle GLCM of grey and hue, hue mean and std) has neither key and reads as it
// was trained: no whole-leaf columns, the uncut mask.
TEST(DiagnosisModelJson, FilesWithoutLeafFeaturesReadAsBefore) {
  phenoarm::core::DiagnosisParams p;
  p.colour_channel = phenoarm::core::ColourChannel::Hue;
  p.colour_statistics = true;
  p.per_angle_features = true;
  p.leaf_colour_anomaly = false;
  auto j = nlohmann::json::parse(diagnosisModelToJson(modelFor(p)));
  j["texture"].erase("leaf_colour_anomaly");
  for (const char* k : {"split_at_edges", "edge_low", "edge_high", "edge_width_px"})
    j["texture"]["segmentation"].erase(k);
  auto old = diagnosisModelFromJson(j.dump(), "old.json");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_FALSE(old->params.leaf_colour_anomaly);
  EXPECT_FALSE(old->params.segmentation.split_at_edges);
  EXPECT_TRUE(old->params.per_angle_features);
  // 2 distances x 4 angles x 13 features, for grey and for hue, then the hue's mean and std.
  EXPECT_EQ(old->classifier.feature_names.size(), 2u * 4 * 13 * 2 + 2);
}

// The built-in model as it was shipped before the whole-leaf features (a copy of
// resources/diagnosis/sim_leaf_model.json of commit b26a9f7): it still loads, as the hue model
// it was, and diagnoses an image with the settings it was trained with.
TEST(DiagnosisModelJson, TheFormerBuiltInModelStillLoads) {
  const auto file = std::filesystem::path(__FILE__).parent_path() / "fixtures" /
                    "diagnosis_model_hue_2026-12.json";
  auto old = phenoarm::core::loadDiagnosisModel(file);
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->params.colour_channel, phenoarm::core::ColourChannel::Hue);
  EXPECT_FALSE(old->params.leaf_colour_anomaly);
  EXPECT_FALSE(old->params.segmentation.split_at_edges);
  EXPECT_TRUE(old->params.per_angle_features);
  EXPECT_EQ(old->classifier.feature_names, phenoarm::core::diagnosisFeatureNames(old->params));
  phenoarm::devices::SimLeafAppearance a;
  a.seed = 5;
  auto d = phenoarm::core::diagnoseLeaf(
      *old, phenoarm::devices::renderSimLeaf(phenoarm::devices::SimDslrCamera{}, a));
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_NEAR(d->posterior[0] + d->posterior[1], 1.0, 1e-9);
}

TEST(DiagnosisModelJson, TemperatureIsOneWithoutTheKeyAndMustBePositive) {
  auto j = nlohmann::json::parse(diagnosisModelToJson(smallModel()));
  j.erase("temperature");
  auto old = diagnosisModelFromJson(j.dump(), "old.json");
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->temperature, 1.0);
  for (const nlohmann::json& bad : {nlohmann::json(0.0), nlohmann::json(-3.0), nlohmann::json("x")}) {
    j["temperature"] = bad;
    auto r = diagnosisModelFromJson(j.dump(), "bad.json");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("temperature"), std::string::npos) << r.error().message;
  }
}
