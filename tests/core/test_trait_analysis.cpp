// SPDX-License-Identifier: GPL-3.0-or-later
// One trait summarised: groups with histograms on shared bins, the effect test when labels
// give the infection status, and a note saying why when nothing does.
#include "core/trait_analysis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/trait_table_builder.h"

namespace phenoarm::core {
namespace {

using testing::InfectionExperiment;

InfectionExperiment experiment() {
  return testing::infectionExperiment();
}

TEST(TraitAnalysis, GroupsShareTheirHistogramBins) {
  const auto a = analyseTrait(experiment().table, "stem_height");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->groups.size(), 2u);
  EXPECT_EQ(a->groups[0].treatment, "mock");
  EXPECT_EQ(a->groups[1].treatment, "virus");
  EXPECT_EQ(a->groups[0].stats.count, 16u);
  EXPECT_EQ(a->groups[0].stats.histogram.edges, a->groups[1].stats.histogram.edges);
  std::size_t binned = 0;
  for (const auto& g : a->groups)
    for (const std::size_t c : g.stats.histogram.counts) binned += c;
  EXPECT_EQ(binned, 32u) << "every value in a bin: the shared range covers them all";
}

TEST(TraitAnalysis, LabelsGiveTheEffectTest) {
  const InfectionExperiment e = experiment();
  const auto a = analyseTrait(e.table, "stem_height", DaySource::SessionDate, e.labels);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(a->effect.has_value()) << a->effect_note;
  ASSERT_EQ(a->effect->coefficients.size(), 3u);
  // log(0.8) = -0.223 per infection; log(1.05) = 0.0488 per day; the wobble is 1 %.
  EXPECT_NEAR(a->effect->coefficients[2].estimate, std::log(0.8), 0.01);
  EXPECT_NEAR(a->effect->coefficients[1].estimate, std::log(1.05), 0.003);
  EXPECT_LT(a->effect->coefficients[2].p, 1e-6);
}

TEST(TraitAnalysis, WithoutAnInfectionStatusTheNoteSaysWhy) {
  const auto a = analyseTrait(experiment().table, "stem_height");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_FALSE(a->effect.has_value());
  EXPECT_NE(a->effect_note.find("ELISA"), std::string::npos) << a->effect_note;
}

TEST(TraitAnalysis, AnUnknownTraitIsRefused) {
  EXPECT_FALSE(analyseTrait(experiment().table, "leaf_colour"));
}

}  // namespace
}  // namespace phenoarm::core
