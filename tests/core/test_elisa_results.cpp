// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/elisa_results.h"

#include <cmath>

#include <gtest/gtest.h>

namespace phenoarm::core {
namespace {

ElisaResults parsed(const std::string& text) {
  auto r = parseElisaResults(text, "elisa.csv");
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? *r : ElisaResults{};
}

std::string errorOf(const std::string& text) {
  auto r = parseElisaResults(text, "elisa.csv");
  EXPECT_FALSE(r) << "parsed, but should have failed: " << text;
  return r ? std::string() : r.error().message;
}

TEST(ElisaResults, CommaTablePlantsSortedById) {
  const auto e = parsed("plant_id,od405\nP2,0.9\nP1,0.05\n");
  ASSERT_EQ(e.plants.size(), 2u);
  EXPECT_EQ(e.plants[0].plant_id, "P1");
  EXPECT_DOUBLE_EQ(e.plants[0].od405, 0.05);
  EXPECT_EQ(e.plants[0].first_line, 3u);  // header line 1, P2 line 2, P1 line 3
  EXPECT_EQ(e.plants[1].plant_id, "P2");
  EXPECT_EQ(e.separator, ',');
  EXPECT_EQ(e.wells, 2u);
  ASSERT_NE(e.find("P2"), nullptr);
  EXPECT_EQ(e.find("P3"), nullptr);
}

TEST(ElisaResults, HeaderSpellingsAnyCaseAnyOrderExtraColumns) {
  for (const char* header : {"plant_id,od405", "Plant_ID,OD405", "plant,od_405", "Sample ID,OD 405",
                             "PLANT,OD405 (nm)", "sample,A405"}) {
    const auto e = parsed(std::string(header) + "\nP1,0.3\n");
    ASSERT_EQ(e.plants.size(), 1u) << header;
    EXPECT_DOUBLE_EQ(e.plants[0].od405, 0.3) << header;
  }
  // Columns swapped and a well column the parser ignores.
  const auto e = parsed("well,OD405,plant_id\nA1,0.25,P7\n");
  ASSERT_EQ(e.plants.size(), 1u);
  EXPECT_EQ(e.plants[0].plant_id, "P7");
  EXPECT_DOUBLE_EQ(e.plants[0].od405, 0.25);
}

TEST(ElisaResults, SemicolonWithDecimalCommaBomAndCrlf) {
  const auto e = parsed("\xEF\xBB\xBFplant_id;OD405\r\nP1;0,153\r\nP2;1.2\r\n");
  EXPECT_EQ(e.separator, ';');
  EXPECT_TRUE(e.decimal_comma);
  ASSERT_EQ(e.plants.size(), 2u);
  EXPECT_DOUBLE_EQ(e.plants[0].od405, 0.153);
  EXPECT_DOUBLE_EQ(e.plants[1].od405, 1.2);
  // A tab-separated export reads the same way.
  const auto t = parsed("plant_id\tod405\nP1\t0,5\n");
  EXPECT_EQ(t.separator, '\t');
  EXPECT_DOUBLE_EQ(t.plants[0].od405, 0.5);
}

TEST(ElisaResults, CommaFileKeepsDecimalPoint) {
  // In a comma file "0,15" is two cells: 0 is the OD, 15 an ignored extra cell.
  const auto e = parsed("plant_id,od405\nP1,0,15\n");
  EXPECT_FALSE(e.decimal_comma);
  EXPECT_DOUBLE_EQ(e.plants[0].od405, 0.0);
}

TEST(ElisaResults, RepeatedWellsAveraged) {
  const auto e = parsed("plant_id,od405\nP1,0.10\nP2,0.50\nP1,0.20\n\nP1,0.30\n");
  ASSERT_EQ(e.plants.size(), 2u);
  EXPECT_EQ(e.wells, 4u);  // the blank line is no well
  EXPECT_EQ(e.plants[0].wells, 3);
  EXPECT_NEAR(e.plants[0].od405, 0.20, 1e-12);  // (0.10 + 0.20 + 0.30) / 3
  EXPECT_EQ(e.plants[0].first_line, 2u);
  const auto rep = e.repeated();
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_EQ(rep[0]->plant_id, "P1");
}

TEST(ElisaResults, BadCellsNameTheLineAndSayWhatToDo) {
  const std::string empty_od = errorOf("plant_id,od405\nP1,0.1\nP2,\n");
  EXPECT_NE(empty_od.find("elisa.csv line 3"), std::string::npos) << empty_od;
  EXPECT_NE(empty_od.find("P2 is empty"), std::string::npos) << empty_od;
  EXPECT_NE(empty_od.find("delete the row"), std::string::npos) << empty_od;
  const std::string text_od = errorOf("plant_id,od405\nP1,0.1\n\nP2,n.d.\n");
  EXPECT_NE(text_od.find("elisa.csv line 4"), std::string::npos) << text_od;
  EXPECT_NE(text_od.find("'n.d.', not a number"), std::string::npos) << text_od;
  EXPECT_NE(errorOf("plant_id,od405\nP1,nan\n").find("not a number"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,od405\n,0.3\n").find("line 2: the plant id is empty"),
            std::string::npos);
  EXPECT_NE(errorOf("plant_id,od405\nP1\n").find("line 2: has 1 cells"), std::string::npos);
}

TEST(ElisaResults, EmptyFileAndMissingColumnsRefused) {
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("\n\n").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,od405\n").find("no data rows"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,infected\nP1,1\n").find("no OD405 column"), std::string::npos);
  EXPECT_NE(errorOf("name,od405\nP1,1\n").find("no plant id column"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,od405\n\"P1,0.2\n").find("never closed"), std::string::npos);
}

TEST(ElisaResults, ThresholdBoundaryIsInfected) {
  EXPECT_TRUE(elisaInfected(0.20, kDefaultElisaThreshold));
  EXPECT_FALSE(elisaInfected(0.199, kDefaultElisaThreshold));  // the reader's next value below
  EXPECT_TRUE(elisaInfected(0.201, kDefaultElisaThreshold));
  // Wells averaging to 0.20 in decimals: in doubles (0.11 + 0.29) / 2 is one rounding error
  // below 0.2 (checked in Python: 0.19999999999999998), and must still be infected; B's
  // (0.1 + 0.2 + 0.3) / 3 lands just above; C is the reader's next value below.
  EXPECT_LT((0.11 + 0.29) / 2, 0.2);
  const auto e = parsed("plant_id,od405\nA,0.11\nA,0.29\nB,0.1\nB,0.2\nB,0.3\nC,0.1999\n");
  const auto labels = elisaLabels(e, kDefaultElisaThreshold);
  EXPECT_TRUE(labels.at("A"));
  EXPECT_TRUE(labels.at("B"));
  EXPECT_FALSE(labels.at("C"));
  // Another threshold moves the boundary.
  EXPECT_FALSE(elisaLabels(e, 0.25).at("A"));
  EXPECT_TRUE(elisaLabels(e, 0.15).at("C"));
}

TEST(ElisaResults, LabelsFromEitherKindOfFile) {
  auto from_od = parseInfectionLabelsOrElisa("plant_id;od405\nP1;0,5\nP2;0,1\n", "x.csv", 0.2);
  ASSERT_TRUE(from_od) << from_od.error().message;
  EXPECT_TRUE(from_od->at("P1"));
  EXPECT_FALSE(from_od->at("P2"));
  auto from_calls = parseInfectionLabelsOrElisa("plant_id,infected\nP1,0\nP2,yes\n", "x.csv", 0.2);
  ASSERT_TRUE(from_calls) << from_calls.error().message;
  EXPECT_FALSE(from_calls->at("P1"));
  EXPECT_TRUE(from_calls->at("P2"));
  EXPECT_TRUE(looksLikeElisaTable("Plant,OD_405\n"));
  EXPECT_FALSE(looksLikeElisaTable("plant_id,infected\n"));
  // The ELISA parser's errors come through.
  auto bad = parseInfectionLabelsOrElisa("plant_id,od405\nP1,high\n", "x.csv", 0.2);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("x.csv line 2"), std::string::npos);
}

PlantDiagnosisCall call(const std::string& id, std::optional<double> p, const std::string& c) {
  return {id, p, c, 1, 2};
}

TEST(ElisaComparison, ConfusionMatrixCountedByHand) {
  // ELISA at 0.20: infected I1 I2 I3 I4 (0.20 on the boundary, 0.5, 1.1, 0.35), healthy H1 H2
  // H3 (0.05, 0.19, 0.1); E1 (0.8) has no call. Calls: I1 I2 positive -> 2 TP; I3 negative ->
  // 1 FN; I4 uncertain -> counted apart; H1 negative, H2 negative -> 2 TN; H3 positive -> 1 FP;
  // X1 positive has no ELISA; N1 has no probability (no image diagnosed) and no ELISA.
  const auto e = parsed(
      "plant_id,od405\nI1,0.20\nI2,0.5\nI3,1.1\nI4,0.35\nH1,0.05\nH2,0.19\nH3,0.1\nE1,0.8\n");
  const std::vector<PlantDiagnosisCall> calls = {
      call("I1", 0.9, "positive"),          call("I2", 0.7, "positive"),
      call("I3", 0.2, "negative"),          call("I4", 0.55, "uncertain"),
      call("H1", 0.1, "negative"),          call("H2", 0.3, "negative"),
      call("H3", 0.95, "positive"),         call("X1", 0.8, "positive"),
      call("N1", std::nullopt, "uncertain")};
  auto c = compareWithElisa(e, calls, kDefaultElisaThreshold);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->true_positive, 2);
  EXPECT_EQ(c->false_negative, 1);
  EXPECT_EQ(c->true_negative, 2);
  EXPECT_EQ(c->false_positive, 1);
  EXPECT_EQ(c->decided(), 6);
  EXPECT_DOUBLE_EQ(c->accuracy(), 4.0 / 6.0);     // (2 TP + 2 TN) / 6 decided
  EXPECT_DOUBLE_EQ(c->sensitivity(), 2.0 / 3.0);  // 2 TP / (2 TP + 1 FN)
  EXPECT_DOUBLE_EQ(c->specificity(), 2.0 / 3.0);  // 2 TN / (2 TN + 1 FP)
  EXPECT_EQ(c->uncertain, std::vector<std::string>{"I4"});
  EXPECT_EQ(c->without_call, std::vector<std::string>{"E1"});
  EXPECT_EQ(c->without_elisa, (std::vector<std::string>{"N1", "X1"}));
  // Every plant of either side has a row: 8 ELISA plants + X1 + N1.
  ASSERT_EQ(c->rows.size(), 10u);
  EXPECT_EQ(c->rows.front().plant_id, "E1");
  EXPECT_TRUE(c->rows.front().call.empty());
  EXPECT_DOUBLE_EQ(*c->rows.front().od405, 0.8);

  // At threshold 0.4 I1 (0.20) and I4 (0.35) are healthy: I1's positive call becomes an FP.
  auto c4 = compareWithElisa(e, calls, 0.4);
  ASSERT_TRUE(c4);
  EXPECT_EQ(c4->true_positive, 1);   // I2
  EXPECT_EQ(c4->false_positive, 2);  // I1, H3
  EXPECT_EQ(c4->false_negative, 1);  // I3
  EXPECT_EQ(c4->true_negative, 2);   // H1, H2
}

TEST(ElisaComparison, NothingDecidedGivesNaNAndBadCallsRefused) {
  const auto e = parsed("plant_id,od405\nP1,0.5\n");
  auto none = compareWithElisa(e, {call("P1", 0.5, "uncertain")}, 0.2);
  ASSERT_TRUE(none);
  EXPECT_EQ(none->decided(), 0);
  EXPECT_TRUE(std::isnan(none->accuracy()));
  EXPECT_TRUE(std::isnan(none->sensitivity()));
  EXPECT_FALSE(
      compareWithElisa(e, {call("P1", 0.9, "positive"), call("P1", 0.9, "positive")}, 0.2));
  EXPECT_FALSE(compareWithElisa(e, {call("P1", 0.9, "maybe")}, 0.2));
}

}  // namespace
}  // namespace phenoarm::core
