// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/trait_observations.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "core/ols_effect_test.h"
#include "core/trait_table.h"

namespace phenoarm::core {
namespace {

// A session's rows as the export writes them: one plant row, then its leaves.
std::vector<std::vector<std::string>> sessionRows(const std::string& id, const std::string& plant,
                                                  const std::string& batch,
                                                  const std::string& created,
                                                  std::optional<double> stem_m,
                                                  std::vector<double> leaves_m,
                                                  std::optional<int> dai = std::nullopt) {
  SessionManifest m;
  m.id = id;
  m.created = created;
  m.plant.id = plant;
  m.plant.batch = batch;
  m.plant.treatment = "inoculated";
  m.plant.days_after_inoculation = dai;
  TraitsDocument doc;
  doc.traits.stem_height_m = stem_m;
  for (std::size_t k = 0; k < leaves_m.size(); ++k) {
    LeafTraits leaf;
    leaf.index = static_cast<int>(k + 1);
    if (leaves_m[k] > 0) leaf.length_m = leaves_m[k];
    doc.traits.leaves.push_back(leaf);
  }
  return traitTableRows(m, doc);
}

std::vector<std::vector<std::string>> table(
    const std::vector<std::vector<std::vector<std::string>>>& sessions,
    std::vector<std::string> header = traitTableColumns()) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : sessions) rows.insert(rows.end(), s.begin(), s.end());
  std::ostringstream csv;
  writeCsv(csv, header, rows);
  return parseCsv(csv.str()).value();
}

TEST(TraitObservations, SessionDatesCountFromTheFirstDayOfEachBatch) {
  // Batch A starts on 2026-02-27, batch B on 2026-03-10; 2026 is not a leap year, so
  // 2026-03-01 is day 2 of batch A.
  const auto t = table({sessionRows("a0", "P1", "A", "2026-02-27T08:00:00Z", 0.030, {}),
                        sessionRows("a1", "P1", "A", "2026-03-01T23:59:59Z", 0.034, {}),
                        sessionRows("b0", "P9", "B", "2026-03-10T12:00:00Z", 0.031, {}),
                        sessionRows("b1", "P9", "B", "2026-03-13T12:00:00Z", std::nullopt, {})});
  auto obs = traitObservations(t, traitSelection("stem_height").value());
  ASSERT_TRUE(obs.ok()) << obs.error().message;
  ASSERT_EQ(obs->rows.size(), 4u);
  EXPECT_EQ(obs->rows[0].day, 0);
  EXPECT_EQ(obs->rows[1].day, 2);
  EXPECT_EQ(obs->rows[2].day, 0);
  EXPECT_EQ(obs->rows[3].day, 3);
  EXPECT_DOUBLE_EQ(obs->rows[1].value, 34.0);  // the table is in mm
  EXPECT_TRUE(std::isnan(obs->rows[3].value));
  EXPECT_EQ(obs->missing, 1u);
  EXPECT_EQ(obs->unlabelled, 3u);  // no labels, no diagnosis column
  EXPECT_EQ(obs->infection_source, "");
  EXPECT_TRUE(effectObservations(*obs).empty());
  const auto grouped = groupedValues(*obs);
  ASSERT_EQ(grouped.size(), 4u);  // missing ones kept, so the statistics count them
  EXPECT_EQ(grouped[2].batch, "B");
}

TEST(TraitObservations, DaysAfterInoculationColumnIsUsedWhenAsked) {
  const auto t = table({sessionRows("s", "P1", "A", "2026-02-27T08:00:00Z", 0.030, {}, 14)});
  auto obs =
      traitObservations(t, traitSelection("stem_height").value(), DaySource::DaysAfterInoculation);
  ASSERT_TRUE(obs.ok());
  EXPECT_EQ(obs->rows[0].day, 14);
  // Without the column's value the day cannot be read: an error naming the line.
  const auto u = table({sessionRows("s", "P1", "A", "2026-02-27T08:00:00Z", 0.030, {})});
  auto bad =
      traitObservations(u, traitSelection("stem_height").value(), DaySource::DaysAfterInoculation);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("line 2"), std::string::npos) << bad.error().message;
}

TEST(TraitObservations, LeafLengthGivesOneObservationPerLeaf) {
  // Two leaves, the second unmeasured (empty cell); labels mark plant P1 infected.
  const auto t = table({sessionRows("s1", "P1", "A", "2026-03-01T08:00:00Z", 0.030, {0.120, -1}),
                        sessionRows("s2", "P2", "A", "2026-03-02T08:00:00Z", 0.031, {0.130})});
  const InfectionLabels labels = {{"P1", true}};
  auto obs =
      traitObservations(t, traitSelection("leaf_length").value(), DaySource::SessionDate, labels);
  ASSERT_TRUE(obs.ok()) << obs.error().message;
  ASSERT_EQ(obs->rows.size(), 3u);
  EXPECT_EQ(obs->rows[0].leaf_index, 1);
  EXPECT_EQ(obs->rows[1].leaf_index, 2);
  EXPECT_EQ(obs->missing, 1u);     // P1's second leaf
  EXPECT_EQ(obs->unlabelled, 1u);  // P2 is not in the labels
  EXPECT_EQ(obs->infection_source, "labels");
  const auto effect = effectObservations(*obs);
  ASSERT_EQ(effect.size(), 1u);
  EXPECT_DOUBLE_EQ(effect[0].trait, 120.0);
  EXPECT_TRUE(effect[0].infected);
  EXPECT_EQ(effect[0].label, "session s1 plant P1 leaf 1");

  auto only2 = traitSelection("leaf_length").value();
  only2.leaf_index = 2;
  auto obs2 = traitObservations(t, only2);
  ASSERT_TRUE(obs2.ok());
  EXPECT_EQ(obs2->rows.size(), 1u);
}

TEST(TraitObservations, DiagnosisColumnAppliesToTheWholeSession) {
  // A table with an extra diagnosis column, the call written on the plant row only.
  auto header = traitTableColumns();
  header.push_back("diagnosis");
  auto s1 = sessionRows("s1", "P1", "A", "2026-03-01T08:00:00Z", 0.030, {0.1});
  auto s2 = sessionRows("s2", "P2", "A", "2026-03-01T08:00:00Z", 0.030, {0.1});
  auto s3 = sessionRows("s3", "P3", "A", "2026-03-01T08:00:00Z", 0.030, {0.1});
  for (auto* s : {&s1, &s2, &s3}) {
    for (auto& row : *s) row.push_back("");
  }
  s1[0].back() = "positive";
  s2[0].back() = "negative";
  s3[0].back() = "not_run";
  const auto t = table({s1, s2, s3}, header);
  auto obs = traitObservations(t, traitSelection("leaf_length").value());
  ASSERT_TRUE(obs.ok()) << obs.error().message;
  EXPECT_EQ(obs->infection_source, "diagnosis column");
  ASSERT_EQ(obs->rows.size(), 3u);
  EXPECT_EQ(obs->rows[0].infected, std::optional<bool>(true));
  EXPECT_EQ(obs->rows[1].infected, std::optional<bool>(false));
  EXPECT_FALSE(obs->rows[2].infected.has_value());
  EXPECT_EQ(obs->unlabelled, 1u);

  s3[0].back() = "maybe";
  auto bad = traitObservations(table({s1, s2, s3}, header), traitSelection("leaf_length").value());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'maybe'"), std::string::npos);
}

TEST(TraitObservations, ExportedDiagnosesGiveTheEffectTestWithoutLabels) {
  // 8 plants x 4 daily sessions, plants P0-P3 diagnosed positive, as the export writes them
  // (diagnosis_call and infected_probability on every row). log(stem height) = log(30) +
  // 0.1 day - 0.2 infected +/- 0.02, the sign alternating so that the deviations cancel
  // within every day and arm: the fit on exact values gives -0.2. Each imaged leaf says the
  // opposite of its plant: only the plant row's call may count.
  std::vector<std::vector<std::vector<std::string>>> sessions;
  for (int p = 0; p < 8; ++p) {
    const bool infected = p < 4;
    for (int d = 0; d < 4; ++d) {
      SessionManifest m;
      m.id = "s" + std::to_string(p) + "_" + std::to_string(d);
      m.created = "2026-12-0" + std::to_string(d + 1) + "T09:00:00Z";
      m.plant.id = "P" + std::to_string(p);
      m.plant.batch = "B1";
      m.plant.treatment = infected ? "inoculated" : "mock";
      TraitsDocument doc;
      const double sign = (p + d) % 2 ? 1 : -1;
      doc.traits.stem_height_m = 0.030 * std::exp(0.1 * d - 0.2 * infected + 0.02 * sign);
      doc.traits.leaves.resize(1);
      doc.traits.leaves[0].index = 1;
      doc.diagnosis.call = infected ? "positive" : "negative";
      doc.diagnosis.infected_probability = infected ? 0.9 : 0.1;
      TraitsLeafDiagnosis leaf;
      leaf.leaf_index = 1;
      leaf.probability = infected ? 0.1 : 0.9;
      leaf.call = infected ? "negative" : "positive";
      doc.diagnosis.per_leaf = {leaf};
      sessions.push_back(traitTableRows(m, doc));
    }
  }
  auto obs = traitObservations(table(sessions), traitSelection("stem_height").value());
  ASSERT_TRUE(obs.ok()) << obs.error().message;
  EXPECT_EQ(obs->infection_source, "diagnosis column");
  EXPECT_EQ(obs->unlabelled, 0u);
  for (const auto& o : obs->rows)
    EXPECT_EQ(o.infected, std::optional<bool>(o.plant_id < "P4")) << o.session_id;
  const auto effect = effectObservations(*obs);
  ASSERT_EQ(effect.size(), 32u);
  auto fit = testInfectionEffect(effect);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  double infected_effect = 0;
  for (const auto& c : fit->coefficients) {
    if (c.name == "infected") infected_effect = c.estimate;
  }
  // The table rounds heights (~24-40 mm) to 0.1 mm: each log value moves by at most
  // 0.05 / 24 = 0.0021, and in this balanced design the infected coefficient is a difference
  // of arm means, so it moves by at most twice that.
  EXPECT_NEAR(infected_effect, -0.2, 0.0042);

  // Never diagnosed (every plant row not_run): no source, so the caller asks for labels.
  for (auto& s : sessions) {
    for (auto& row : s) {
      row[18] = row[6] == "plant" ? "not_run" : "";  // diagnosis_call
      row[19] = "";                                   // infected_probability
    }
  }
  auto undiagnosed = traitObservations(table(sessions), traitSelection("stem_height").value());
  ASSERT_TRUE(undiagnosed.ok()) << undiagnosed.error().message;
  EXPECT_EQ(undiagnosed->infection_source, "");
  EXPECT_EQ(undiagnosed->unlabelled, 32u);
  EXPECT_TRUE(effectObservations(*undiagnosed).empty());
}

TEST(TraitObservations, TableErrorsNameTheProblem) {
  auto sel = traitSelection("stem_height").value();
  auto no_col = traitObservations({{"session_id", "plant_id"}}, sel);
  ASSERT_FALSE(no_col.ok());
  EXPECT_NE(no_col.error().message.find("'batch'"), std::string::npos) << no_col.error().message;

  auto t = table({sessionRows("s", "P1", "A", "yesterday", 0.030, {})});
  auto bad_date = traitObservations(t, sel);
  ASSERT_FALSE(bad_date.ok());
  EXPECT_NE(bad_date.error().message.find("'yesterday'"), std::string::npos);

  auto u = table({sessionRows("s", "P1", "A", "2026-03-01", 0.030, {})});
  u[1][9] = "12,5 mm";
  auto bad_number = traitObservations(u, sel);
  ASSERT_FALSE(bad_number.ok());
  EXPECT_NE(bad_number.error().message.find("not a number"), std::string::npos);

  u[1].pop_back();
  EXPECT_FALSE(traitObservations(u, sel).ok());  // wrong width

  auto unknown = traitSelection("height");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("stem_height"), std::string::npos);  // lists the names
}

TEST(InfectionLabels, ParsesCallsInAnyColumnOrder) {
  auto labels = parseInfectionLabels(
      "well,infected,plant_id\nA1,1,P1\nA2,healthy,P2\nA3,Positive,P3\n\n", "e.csv");
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  EXPECT_EQ(labels->size(), 3u);
  EXPECT_TRUE(labels->at("P1"));
  EXPECT_FALSE(labels->at("P2"));
  EXPECT_TRUE(labels->at("P3"));
}

TEST(InfectionLabels, BadFilesAreErrorsNamingTheLine) {
  auto no_header = parseInfectionLabels("P1,1\n", "e.csv");
  ASSERT_FALSE(no_header.ok());
  EXPECT_NE(no_header.error().message.find("plant_id and infected"), std::string::npos);
  auto bad_value = parseInfectionLabels("plant_id,infected\nP1,1\nP2,maybe\n", "e.csv");
  ASSERT_FALSE(bad_value.ok());
  EXPECT_NE(bad_value.error().message.find("e.csv line 3"), std::string::npos)
      << bad_value.error().message;
  auto conflict = parseInfectionLabels("plant_id,infected\nP1,1\nP1,0\n", "e.csv");
  ASSERT_FALSE(conflict.ok());
  EXPECT_NE(conflict.error().message.find("different call"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::core
