// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/truth.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

using phenoarm::testing::TempDir;

PlantTruth makeTruth() {
  PlantTruth t;
  t.source = "simulation";
  t.leaf_count = 2;
  t.stem_height_m = 0.112;
  t.plant_height_m = 0.41;
  t.stem_diameter_m = 0.0095;
  t.infected = false;
  for (int k = 1; k <= 2; ++k) {
    LeafTruth leaf;
    leaf.index = k;
    leaf.length_m = 0.18 + 0.01 * k;
    leaf.width_m = 0.022;
    leaf.area_m2 = 0.0029;
    leaf.inclination_rad = 35.0 * kPi / 180.0;
    leaf.azimuth_rad = (k == 1 ? 90.0 : -135.0) * kPi / 180.0;
    leaf.base_base = Eigen::Vector3d(0.55, 0.0, 0.1 + 0.05 * k);
    leaf.tip_base = Eigen::Vector3d(0.55, 0.15, 0.2 + 0.05 * k);
    leaf.center_base = Eigen::Vector3d(0.55, 0.08, 0.17 + 0.05 * k);
    leaf.midrib_base = {leaf.base_base, leaf.center_base, leaf.tip_base};
    t.leaves.push_back(leaf);
  }
  return t;
}

// m -> mm -> m multiplies and divides by 1000, which may change the last bit; 1e-12 relative
// is far below any measurement and far above double rounding (1e-16).
void expectClose(double a, double b) {
  EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::fabs(a)));
}

TEST(Truth, RoundTripsThroughTheFile) {
  TempDir tmp;
  const PlantTruth t = makeTruth();
  ASSERT_TRUE(writeTruth(tmp.path(), t).ok());
  // Only truth.json in truth/, no temporary file left.
  std::vector<fs::path> entries(fs::directory_iterator(tmp.path() / "truth"),
                                fs::directory_iterator());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].filename(), "truth.json");
  auto back = readTruth(tmp.path());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->source, t.source);
  EXPECT_EQ(back->leaf_count, t.leaf_count);
  expectClose(back->stem_height_m, t.stem_height_m);
  expectClose(back->plant_height_m, t.plant_height_m);
  expectClose(back->stem_diameter_m, t.stem_diameter_m);
  EXPECT_EQ(back->infected, t.infected);
  ASSERT_EQ(back->leaves.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const LeafTruth& a = t.leaves[i];
    const LeafTruth& b = back->leaves[i];
    EXPECT_EQ(a.index, b.index);
    expectClose(a.length_m, b.length_m);
    expectClose(a.width_m, b.width_m);
    expectClose(a.area_m2, b.area_m2);
    expectClose(a.inclination_rad, b.inclination_rad);
    expectClose(a.azimuth_rad, b.azimuth_rad);
    // Positions are written in metres, unchanged.
    EXPECT_EQ(a.base_base, b.base_base);
    EXPECT_EQ(a.tip_base, b.tip_base);
    EXPECT_EQ(a.center_base, b.center_base);
    EXPECT_EQ(a.midrib_base, b.midrib_base);
  }
}

TEST(Truth, WritesSpecNamesInMillimetresAndDegrees) {
  json j = json::parse(serializeTruth(makeTruth()));
  EXPECT_EQ(j["schema"], "phenoarm.truth/1");
  EXPECT_NEAR(j["plant"]["stem_height_mm"].get<double>(), 112.0, 1e-9);  // 0.112 m
  EXPECT_NEAR(j["plant"]["stem_diameter_mm"].get<double>(), 9.5, 1e-9);  // 0.0095 m
  EXPECT_EQ(j["plant"]["infected"], false);
  EXPECT_NEAR(j["leaves"][0]["length_mm"].get<double>(), 190.0, 1e-9);  // 0.18 + 0.01 m
  EXPECT_NEAR(j["leaves"][0]["area_mm2"].get<double>(), 2900.0, 1e-9);  // 0.0029 m2 = 2900 mm2
  EXPECT_NEAR(j["leaves"][0]["inclination_deg"].get<double>(), 35.0, 1e-9);
  EXPECT_NEAR(j["leaves"][1]["azimuth_deg"].get<double>(), -135.0, 1e-9);
  // Positions stay in metres, the very doubles of the struct (0.1 + 0.05 is not exactly 0.15).
  EXPECT_EQ(j["leaves"][0]["base_base"], json::array({0.55, 0.0, 0.1 + 0.05}));
  EXPECT_EQ(j["leaves"][0]["midrib_base"].size(), 3u);
}

TEST(Truth, UnknownInfectionIsNull) {
  PlantTruth t = makeTruth();
  t.infected.reset();
  json j = json::parse(serializeTruth(t));
  EXPECT_TRUE(j["plant"]["infected"].is_null());
  auto back = parseTruth(j.dump(), "t");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->infected.has_value());
}

TEST(Truth, InfectionSeverityIsAnOptionalExtraKey) {
  PlantTruth t = makeTruth();
  EXPECT_FALSE(json::parse(serializeTruth(t))["plant"].contains("infection_severity"));
  t.infected = true;
  t.infection_severity = 0.625;  // exact in binary, so it survives the text unchanged
  json j = json::parse(serializeTruth(t));
  EXPECT_EQ(j["plant"]["infection_severity"], 0.625);
  auto back = parseTruth(j.dump(), "t");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->infection_severity, std::optional<double>(0.625));
  j["plant"].erase("infection_severity");
  back = parseTruth(j.dump(), "t");
  ASSERT_TRUE(back.ok());
  EXPECT_FALSE(back->infection_severity.has_value());
}

TEST(Truth, SimulationSeedIsAnOptionalExtraKeyKeptExactly) {
  PlantTruth t = makeTruth();
  EXPECT_FALSE(json::parse(serializeTruth(t)).contains("simulation_seed"));
  t.simulation_seed = (1ull << 62) + 3;  // beyond a double's 53 bits: must stay an integer
  auto back = parseTruth(serializeTruth(t), "t");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->simulation_seed, t.simulation_seed);
  json j = json::parse(serializeTruth(t));
  j["simulation_seed"] = -1;
  back = parseTruth(j.dump(), "t");
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("simulation_seed"), std::string::npos) << back.error().message;
}

TEST(Truth, ParsesTheSpecExample) {
  // The spec's example; it has no midrib_base, which is optional.
  auto t = parseTruth(R"({
    "schema": "phenoarm.truth/1",
    "source": "simulation",
    "plant": {"leaf_count": 5, "stem_height_mm": 112.0, "plant_height_mm": 410.0,
              "stem_diameter_mm": 9.5, "infected": false},
    "leaves": [
      {"index": 1, "length_mm": 180.0, "width_mm": 22.0, "area_mm2": 2900.0,
       "inclination_deg": 35.0, "azimuth_deg": 90.0,
       "base_base": [0.5, 0.0, 0.1], "tip_base": [0.6, 0.0, 0.2], "center_base": [0.55, 0.0, 0.16]}
    ]
  })",
                      "example");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->leaf_count, 5);
  EXPECT_NEAR(t->plant_height_m, 0.41, 1e-15);
  ASSERT_EQ(t->leaves.size(), 1u);
  EXPECT_NEAR(t->leaves[0].length_m, 0.18, 1e-15);
  EXPECT_NEAR(t->leaves[0].area_m2, 0.0029, 1e-15);
  EXPECT_NEAR(t->leaves[0].azimuth_rad, kPi / 2, 1e-15);
  EXPECT_TRUE(t->leaves[0].midrib_base.empty());
}

TEST(Truth, RejectsBadFilesNamingPathAndProblem) {
  const json good = json::parse(serializeTruth(makeTruth()));
  struct Case {
    json doc;
    ErrorCode code;
    std::string problem;
  };
  std::vector<Case> cases;
  json j = good;
  j["schema"] = "phenoarm.truth/3";
  cases.push_back(
      {j, ErrorCode::Unsupported, "schema: \"phenoarm.truth/3\" was written by a newer phenoarm"});
  j = good;
  j["leaves"][0].erase("width_mm");
  cases.push_back({j, ErrorCode::InvalidInput, "leaves[0].width_mm: missing"});
  j = good;
  j["plant"]["infected"] = "yes";
  cases.push_back({j, ErrorCode::InvalidInput, "plant.infected: expected true, false or null"});
  j = good;
  j["leaves"][1]["midrib_base"][1] = json::array({1, 2});
  cases.push_back({j, ErrorCode::InvalidInput, "leaves[1].midrib_base[1]: expected [x, y, z]"});
  j = good;
  j.erase("plant");
  cases.push_back({j, ErrorCode::InvalidInput, "plant: missing"});
  for (const Case& c : cases) {
    auto t = parseTruth(c.doc.dump(), "/s/truth/truth.json");
    ASSERT_FALSE(t.ok()) << c.problem;
    EXPECT_EQ(t.error().code, c.code) << t.error().message;
    EXPECT_NE(t.error().message.find("/s/truth/truth.json: " + c.problem), std::string::npos)
        << t.error().message;
  }
  auto bad = parseTruth("{\"schema\": ", "/s/truth/truth.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("/s/truth/truth.json: malformed JSON"), std::string::npos);
}

TEST(Truth, MissingFileIsNotFound) {
  TempDir tmp;
  auto t = readTruth(tmp.path());
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, ErrorCode::NotFound);
  EXPECT_NE(t.error().message.find("truth.json"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
