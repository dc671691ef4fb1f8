// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_table.h"

#include <gtest/gtest.h>

#include <sstream>

namespace phenoarm::core {
namespace {

TEST(TraitTable, OneRowPerPlantAndPerLeafWithUnitsInTheHeader) {
  SessionManifest m;
  m.id = "s1";
  m.created = "2026-12-14T10:03:22Z";
  m.plant.id = "11A";
  m.plant.batch = "1";
  m.plant.treatment = "mock, \"control\"";  // needs quoting in CSV
  m.plant.days_after_inoculation = 14;
  TraitsDocument doc;
  doc.traits.leaf_count = 2;
  doc.traits.stem_height_m = 0.1123;
  LeafTraits leaf;
  leaf.index = 1;
  leaf.length_m = 0.1804;
  leaf.points = 77;
  doc.traits.leaves = {leaf, LeafTraits{}};
  doc.traits.leaves[1].index = 2;

  const auto rows = traitTableRows(m, doc);
  ASSERT_EQ(rows.size(), 3u);  // the plant and its two leaves
  std::ostringstream csv;
  writeCsv(csv, traitTableColumns(), rows);
  auto parsed = parseCsv(csv.str());
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  ASSERT_EQ(parsed->size(), 4u);
  const auto& header = (*parsed)[0];
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(column("stem_height_mm"), header.size());
  ASSERT_LT(column("leaf_length_mm"), header.size());
  const auto& plant = (*parsed)[1];
  EXPECT_EQ(plant[column("level")], "plant");
  EXPECT_EQ(plant[column("treatment")], "mock, \"control\"");  // quoting survives the round trip
  EXPECT_EQ(plant[column("stem_height_mm")], "112.3");         // 0.1123 m in mm, one decimal
  EXPECT_EQ(plant[column("stem_diameter_mm")], "");            // unmeasured: empty, not zero
  EXPECT_EQ(plant[column("days_after_inoculation")], "14");
  const auto& leaf1 = (*parsed)[2];
  EXPECT_EQ(leaf1[column("level")], "leaf");
  EXPECT_EQ(leaf1[column("leaf_index")], "1");
  EXPECT_EQ(leaf1[column("leaf_length_mm")], "180.4");
  EXPECT_EQ(leaf1[column("stem_height_mm")], "");
  EXPECT_EQ((*parsed)[3][column("leaf_length_mm")], "");
  for (const auto& row : *parsed) EXPECT_EQ(row.size(), header.size());
}

TEST(TraitTable, DiagnosisColumnsComeLastWithThePlantsCallAndEachImagedLeafs) {
  const auto& columns = traitTableColumns();
  ASSERT_EQ(columns.size(), 21u);
  // Appended: the 18 columns readers by position know keep their places, then the two of
  // version 1 of the diagnosis.
  EXPECT_EQ(columns[17], "leaf_points");
  EXPECT_EQ(columns[18], "diagnosis_call");
  EXPECT_EQ(columns[19], "infected_probability");
  EXPECT_EQ(columns[20], "diagnosis_colour_only");

  SessionManifest m;
  m.id = "s1";
  TraitsDocument doc;
  doc.traits.leaves.resize(3);
  for (int i = 0; i < 3; ++i) doc.traits.leaves[static_cast<std::size_t>(i)].index = i + 1;
  // Never diagnosed: the plant row says so, no probability; the leaf rows are empty.
  auto rows = traitTableRows(m, doc);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][18], "not_run");
  EXPECT_EQ(rows[0][19], "");
  for (std::size_t r = 1; r < 4; ++r) {
    EXPECT_EQ(rows[r][18], "") << r;
    EXPECT_EQ(rows[r][19], "") << r;
    EXPECT_EQ(rows[r][20], "") << r;
  }

  // Diagnosed from two images: leaf 3's (twice: the first counts) and leaf 1's, which could
  // not be diagnosed; leaf 2 was not imaged.
  doc.diagnosis.call = "uncertain";
  doc.diagnosis.infected_probability = 0.5626;
  TraitsLeafDiagnosis leaf3;
  leaf3.leaf_index = 3;
  leaf3.probability = 0.9174;
  leaf3.call = "positive";
  TraitsLeafDiagnosis leaf3_again = leaf3;
  leaf3_again.probability = 0.2;
  leaf3_again.call = "negative";
  leaf3_again.leaf_colour_only = true;
  TraitsLeafDiagnosis leaf1;
  leaf1.leaf_index = 1;
  leaf1.error = "no leaf in the image";
  doc.diagnosis.per_leaf = {leaf1, leaf3, leaf3_again};
  rows = traitTableRows(m, doc);
  for (const auto& row : rows) EXPECT_EQ(row.size(), columns.size());
  EXPECT_EQ(rows[0][18], "uncertain");
  EXPECT_EQ(rows[0][19], "0.563");  // three decimals, rounded
  EXPECT_EQ(rows[1][18], "");       // leaf 1: imaged, not diagnosed
  EXPECT_EQ(rows[1][19], "");
  EXPECT_EQ(rows[2][18], "");  // leaf 2: not imaged
  EXPECT_EQ(rows[3][18], "positive");
  EXPECT_EQ(rows[3][19], "0.917");
  EXPECT_EQ(rows[0][20], "");  // the plant's call has no basis of its own
  EXPECT_EQ(rows[1][20], "");
  EXPECT_EQ(rows[2][20], "");
  EXPECT_EQ(rows[3][20], "false");  // from texture windows
  doc.diagnosis.per_leaf[1].leaf_colour_only = true;
  EXPECT_EQ(traitTableRows(m, doc)[3][20], "true");
}

TEST(TraitTable, UnterminatedQuoteIsAnError) {
  auto parsed = parseCsv("a,b\n\"open,1\n2,3\n");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("line 2"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
