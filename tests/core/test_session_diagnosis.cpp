// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/session_diagnosis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/file_io.h"
#include "core/image_io.h"
#include "core/session.h"
#include "core/traits_io.h"
#include "devices/dslr/sim_leaf_renderer.h"
#include "devices/dslr/sim_plant_dslr.h"
#include "devices/sim/plant_infection.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
namespace dev = phenoarm::devices;
using phenoarm::testing::TempDir;

/// A model trained on simulated leaves as simulate-leaves makes them: 8 healthy and 8
/// infected leaves, severities spread over the simulated plants' range 0.3..1.
const DiagnosisModel& model() {
  static const DiagnosisModel m = [] {
    const DiagnosisParams params;
    TrainingSet set;
    set.classes = {"healthy", "infected"};
    const dev::SimDslrCamera camera;
    for (int k = 0; k < 8; ++k) {
      for (int infected = 0; infected <= 1; ++infected) {
        dev::SimLeafAppearance a;
        a.seed = 5000 + 2 * k + infected;
        a.infected = infected == 1;
        a.severity = 0.3 + 0.7 * k / 7.0;
        addTrainingImage(set, dev::renderSimLeaf(camera, a), infected, "train", params);
      }
    }
    auto trained = trainDiagnosis(set, params);
    EXPECT_TRUE(trained.ok()) << trained.error().message;
    return *trained;
  }();
  return m;
}

/// A processed-looking session of a simulated plant whose `leaves` top leaves were imaged as
/// the simulated DSLR shows them (SimPlantDslr::leafAppearance).
fs::path makeSession(const fs::path& root, const std::string& id, const PlantTruth& plant,
                     int leaves = 2) {
  const fs::path dir = root / id;
  SessionManifest m;
  m.id = id;
  m.plant.id = id;
  m.extra["operator_note"] = "kept";
  TraitsDocument doc;
  doc.session_id = id;
  doc.plant_id = id;
  doc.software = "phenoarm test";
  doc.parameters = {{"method", "thesis"}};
  doc.traits.leaf_count = 5;
  doc.traits.stem_height_m = 0.11;
  doc.traits.warnings = {"leaf 2: width not measured"};
  doc.timing_ms["total"] = 12.5;
  for (int k = 1; k <= 5; ++k) {
    LeafTraits l;
    l.index = k;
    l.length_m = 0.1 + 0.01 * k;
    doc.traits.leaves.push_back(l);
  }
  EXPECT_TRUE(writeTraits(dir, doc).ok());
  const dev::SimDslrCamera camera;
  for (int i = 0; i < leaves; ++i) {
    const int leaf = 5 - i;
    ImageRecord r;
    r.file = "images/leaf_0" + std::to_string(i) + ".png";
    r.leaf_index = leaf;
    r.purpose = "diagnosis";
    r.time = "2026-12-14T10:04:02.500Z";
    EXPECT_TRUE(
        writeImage(dir / r.file,
                   dev::renderSimLeaf(camera, dev::SimPlantDslr::leafAppearance(plant, leaf, 3)))
            .ok());
    m.images.push_back(r);
  }
  EXPECT_TRUE(writeSessionManifest(dir, m).ok());
  return dir;
}

PlantTruth plantOf(std::uint64_t seed) {
  const dev::sim::PlantInfection inf = dev::sim::simulatedInfection(seed);
  PlantTruth t;
  t.infected = inf.infected;
  t.infection_severity = inf.severity;
  return t;
}

/// The first seed from 1 whose simulated plant is (not) infected; infected ones with severity
/// at least 0.5: the plumbing is tested here, mild cases are bench-diagnosis's subject.
std::uint64_t firstSeed(bool infected) {
  for (std::uint64_t s = 1;; ++s) {
    const auto inf = dev::sim::simulatedInfection(s);
    if (inf.infected == infected && (!infected || inf.severity >= 0.5)) return s;
  }
}

nlohmann::ordered_json readJson(const fs::path& file) {
  return nlohmann::ordered_json::parse(*readWholeFile(file));
}

TEST(SessionDiagnosis, InfectedSimulatedPlantIsPositiveAndHealthyNegative) {
  TempDir tmp("session_diag");
  for (bool infected : {true, false}) {
    const std::uint64_t seed = firstSeed(infected);
    const fs::path dir = makeSession(tmp.path(), "SIM-" + std::to_string(seed), plantOf(seed));
    auto d = diagnoseSession(dir, model());
    ASSERT_TRUE(d.ok()) << d.error().message;
    ASSERT_TRUE(d->infected_probability);
    EXPECT_EQ(d->call, infected ? "positive" : "negative")
        << "seed " << seed << " p " << *d->infected_probability;
    EXPECT_EQ(d->leaves_diagnosed, 2u);
    const auto j = readJson(dir / "results" / "traits.json").at("diagnosis");
    EXPECT_EQ(j.at("call"), d->call);
    EXPECT_DOUBLE_EQ(j.at("infected_probability").get<double>(), *d->infected_probability);
    ASSERT_EQ(j.at("per_leaf").size(), 2u);
    EXPECT_EQ(j.at("per_leaf")[0].at("leaf_index"), 5);  // acquisition order: top first
    EXPECT_EQ(j.at("per_leaf")[1].at("leaf_index"), 4);
    for (const auto& leaf : j.at("per_leaf")) {
      const double p = leaf.at("probability").get<double>();
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 1.0);
    }
  }
}

TEST(SessionDiagnosis, WritesTheBlockAndKeepsTheRestOfTraitsJson) {
  TempDir tmp("session_diag");
  const fs::path dir = makeSession(tmp.path(), "S1", plantOf(firstSeed(true)));
  const fs::path traits = dir / "results" / "traits.json";
  auto before = readJson(traits);
  before["extra_tool_key"] = {{"kept", true}};  // an unknown key another tool added
  ASSERT_TRUE(writeFileAtomically(traits, before.dump(2) + "\n").ok());
  EXPECT_EQ(before.at("diagnosis").at("call"), "not_run");

  ASSERT_TRUE(diagnoseSession(dir, model()).ok());
  auto after = readJson(traits);
  std::vector<std::string> keys_before, keys_after;
  for (const auto& [k, v] : before.items()) keys_before.push_back(k);
  for (const auto& [k, v] : after.items()) keys_after.push_back(k);
  EXPECT_EQ(keys_before, keys_after);  // same keys, same order
  EXPECT_NE(after.at("diagnosis").at("call"), "not_run");
  before.erase("diagnosis");
  after.erase("diagnosis");
  EXPECT_EQ(before, after);
  // traits_io still reads it.
  EXPECT_TRUE(readTraits(dir).ok());
}

TEST(SessionDiagnosis, AnUndiagnosableImageIsListedWithItsReason) {
  TempDir tmp("session_diag");
  const fs::path dir = makeSession(tmp.path(), "S2", plantOf(firstSeed(false)), 2);
  // The second image: dark grey, no leaf to segment.
  Image8 grey = Image8::zeros(160, 120, 3);
  for (auto& v : grey.pixels) v = 60;
  ASSERT_TRUE(writeImage(dir / "images" / "leaf_01.png", grey).ok());
  auto d = diagnoseSession(dir, model());
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->leaves_diagnosed, 1u);
  ASSERT_EQ(d->per_leaf.size(), 2u);
  EXPECT_TRUE(d->per_leaf[0].probability);
  EXPECT_FALSE(d->per_leaf[1].probability);
  EXPECT_FALSE(d->per_leaf[1].error.empty());
  const auto leaf = readJson(dir / "results" / "traits.json").at("diagnosis").at("per_leaf")[1];
  EXPECT_TRUE(leaf.at("probability").is_null());
  EXPECT_FALSE(leaf.at("error").get<std::string>().empty());
}

TEST(SessionDiagnosis, RefusesSessionsWithoutImagesOrTraits) {
  TempDir tmp("session_diag");
  const fs::path none = makeSession(tmp.path(), "S3", plantOf(1), 0);
  const std::string before = *readWholeFile(none / "results" / "traits.json");
  auto d = diagnoseSession(none, model());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::NotFound);
  EXPECT_NE(d.error().message.find("image-leaves"), std::string::npos) << d.error().message;
  EXPECT_EQ(*readWholeFile(none / "results" / "traits.json"), before);  // untouched

  const fs::path unprocessed = makeSession(tmp.path(), "S4", plantOf(1), 1);
  fs::remove(unprocessed / "results" / "traits.json");
  d = diagnoseSession(unprocessed, model());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, ErrorCode::NotFound);
  EXPECT_NE(d.error().message.find("phenoarm-cli process"), std::string::npos) << d.error().message;
}

TEST(SessionDiagnosis, CallsWithAnUncertainBandAroundOneHalf) {
  EXPECT_EQ(diagnosisCall(0.65, 0.1), "positive");
  EXPECT_EQ(diagnosisCall(0.55, 0.1), "uncertain");
  EXPECT_EQ(diagnosisCall(0.45, 0.1), "uncertain");
  EXPECT_EQ(diagnosisCall(0.35, 0.1), "negative");
  EXPECT_EQ(diagnosisCall(0.51, 0.0), "positive");
  EXPECT_EQ(diagnosisCall(std::nullopt, 0.1), "uncertain");
  EXPECT_EQ(diagnosisCall(std::nan(""), 0.1), "uncertain");
}

}  // namespace
}  // namespace phenoarm::core
