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

TEST(TraitTable, UnterminatedQuoteIsAnError) {
  auto parsed = parseCsv("a,b\n\"open,1\n2,3\n");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("line 2"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
