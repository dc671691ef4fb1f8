// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "core/haralick_features.h"
#include "core/image_io.h"
#include "core/posterior_temperature.h"
#include "devices/dslr/sim_leaf_renderer.h"
#include "tests/support/temp_dir.h"

using phenoarm::core::combinePosteriors;
using phenoarm::core::PosteriorCombination;

namespace {

// A flat simulated DSLR leaf image (the default camera).
phenoarm::core::Image8 simLeaf(std::uint64_t seed, bool infected, double severity) {
  phenoarm::devices::SimLeafAppearance a;
  a.seed = seed;
  a.infected = infected;
  a.severity = severity;
  return phenoarm::devices::renderSimLeaf(phenoarm::devices::SimDslrCamera{}, a);
}

}  // namespace

TEST(Diagnosis, CombinePosteriorsByHand) {
  const std::vector<std::vector<double>> p{{0.9, 0.1}, {0.5, 0.5}};
  auto mean = combinePosteriors(p, PosteriorCombination::MeanProbability);
  ASSERT_TRUE(mean.ok());
  EXPECT_NEAR((*mean)[0], 0.7, 1e-12);
  // Geometric: sqrt(0.45) : sqrt(0.05) = 3 : 1 -> 0.75.
  auto geo = combinePosteriors(p, PosteriorCombination::MeanLogProbability);
  ASSERT_TRUE(geo.ok());
  EXPECT_NEAR((*geo)[0], 0.75, 1e-12);
  EXPECT_NEAR((*geo)[0] + (*geo)[1], 1.0, 1e-12);
  // An underflowed 0 is floored, not -inf: the result stays a distribution.
  auto z = combinePosteriors({{1.0, 0.0}, {0.0, 1.0}}, PosteriorCombination::MeanLogProbability);
  ASSERT_TRUE(z.ok());
  EXPECT_NEAR((*z)[0], 0.5, 1e-12);
  EXPECT_FALSE(combinePosteriors({}, PosteriorCombination::MeanProbability).ok());
  EXPECT_FALSE(combinePosteriors({{1.0}, {0.5, 0.5}}, PosteriorCombination::MeanProbability).ok());
}

// End to end on a few simulated images: train from a labelled folder, then strongly infected
// and healthy leaves not seen in training are called right. Strong symptoms (severity 0.9,
// whole view) are the easy case; the bench reports the hard ones.
TEST(Diagnosis, TrainsFromAFolderAndSeparatesStrongSymptoms) {
  phenoarm::testing::TempDir dir("diagnosis_train");
  for (int k = 0; k < 6; ++k) {
    for (bool infected : {false, true}) {
      auto st = phenoarm::core::writeImage(
          dir.path() / (infected ? "infected" : "healthy") / ("leaf" + std::to_string(k) + ".png"),
          simLeaf(100 + k * 2 + infected, infected, 0.9));
      ASSERT_TRUE(st.ok()) << st.error().message;
    }
  }
  auto model = phenoarm::core::trainDiagnosisFromFolder(dir.path());
  ASSERT_TRUE(model.ok()) << model.error().message;
  EXPECT_EQ(model->classifier.classes, (std::vector<std::string>{"healthy", "infected"}));
  EXPECT_EQ(model->training_images, 12);
  std::vector<phenoarm::core::LeafDiagnosis> plant;
  std::vector<phenoarm::core::Image8> plant_images;
  for (int k = 0; k < 3; ++k) {
    for (bool infected : {false, true}) {
      const std::uint64_t seed = 900 + k * 2 + infected;
      auto image = simLeaf(seed, infected, 0.9);
      auto d = phenoarm::core::diagnoseLeaf(*model, image);
      ASSERT_TRUE(d.ok()) << d.error().message;
      EXPECT_EQ(d->positive, infected) << "seed " << seed << " p " << d->p_positive;
      EXPECT_NEAR(d->posterior[0] + d->posterior[1], 1.0, 1e-9);
      if (infected) {
        plant.push_back(std::move(d.value()));
        plant_images.push_back(std::move(image));
      }
    }
  }
  auto call = phenoarm::core::diagnosePlant(*model, plant);
  ASSERT_TRUE(call.ok());
  EXPECT_TRUE(call->positive);
  EXPECT_EQ(call->leaves, 3u);

  // The model's temperature divides each leaf's log-odds, and so the plant's; the calls stay.
  auto tempered = *model;
  tempered.temperature = 4.0;
  std::vector<phenoarm::core::LeafDiagnosis> tempered_plant;
  for (std::size_t i = 0; i < plant.size(); ++i) {
    const auto& leaf = plant[i];
    auto d = phenoarm::core::diagnoseLeaf(tempered, plant_images[i]);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(phenoarm::core::positiveLogOdds(d->posterior, 1),
                phenoarm::core::positiveLogOdds(leaf.posterior, 1) / 4.0, 1e-6);
    EXPECT_EQ(d->positive, leaf.positive);
    tempered_plant.push_back(std::move(d.value()));
  }
  auto tempered_call = phenoarm::core::diagnosePlant(tempered, tempered_plant);
  ASSERT_TRUE(tempered_call.ok());
  EXPECT_NEAR(phenoarm::core::positiveLogOdds(tempered_call->posterior, 1),
              phenoarm::core::positiveLogOdds(call->posterior, 1) / 4.0, 1e-6);
}

// A leaf too narrow for any texture window (here: windows wider than the blade) is called from
// the whole-leaf colour features alone; a model without them still fails with what to do.
TEST(Diagnosis, LeafWithoutAWindowIsCalledFromItsColourAlone) {
  phenoarm::core::TrainingSet set;
  set.classes = {"healthy", "infected"};
  for (int k = 0; k < 8; ++k) {
    for (bool infected : {false, true}) {
      phenoarm::core::addTrainingImage(set, simLeaf(300 + k * 2 + infected, infected, 0.9),
                                       infected, "leaf" + std::to_string(k), {});
    }
  }
  auto model = phenoarm::core::trainDiagnosis(set, {});
  ASSERT_TRUE(model.ok()) << model.error().message;
  phenoarm::core::DiagnosisModel narrow = *model;
  narrow.params.windows.side_px = 1000;  // wider than any blade in these images
  for (bool infected : {false, true}) {
    const auto image = simLeaf(950 + infected, infected, 0.9);
    auto windows = phenoarm::core::diagnoseLeaf(*model, image);
    auto d = phenoarm::core::diagnoseLeaf(narrow, image);
    ASSERT_TRUE(windows.ok() && d.ok()) << (d.ok() ? "" : d.error().message);
    EXPECT_FALSE(windows->leaf_colour_only);
    EXPECT_TRUE(d->leaf_colour_only);
    EXPECT_TRUE(d->window_posteriors.empty());
    EXPECT_EQ(d->positive, infected) << "p " << d->p_positive;
    EXPECT_NEAR(d->posterior[0] + d->posterior[1], 1.0, 1e-9);
    // The same call as from the colour features of the image with windows: windows do not
    // enter it.
    auto colour = phenoarm::core::diagnoseLeafColourOnly(*model, image);
    ASSERT_TRUE(colour.ok());
    EXPECT_NEAR(colour->p_positive, d->p_positive, 1e-12);
  }
  phenoarm::core::DiagnosisParams no_leaf_features;
  no_leaf_features.leaf_colour_anomaly = false;
  phenoarm::core::TrainingSet plain = set;
  plain.x.clear();
  plain.y.clear();
  plain.feature_names.clear();
  for (int k = 0; k < 8; ++k) {
    for (bool infected : {false, true}) {
      phenoarm::core::addTrainingImage(plain, simLeaf(300 + k * 2 + infected, infected, 0.9),
                                       infected, "leaf" + std::to_string(k), no_leaf_features);
    }
  }
  auto windows_only = phenoarm::core::trainDiagnosis(plain, no_leaf_features);
  ASSERT_TRUE(windows_only.ok()) << windows_only.error().message;
  windows_only->params.windows.side_px = 1000;
  auto r = phenoarm::core::diagnoseLeaf(*windows_only, simLeaf(950, false, 0.0));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("smaller windows"), std::string::npos) << r.error().message;
}

TEST(Diagnosis, TrainingFolderErrorsSayWhatToDo) {
  auto r = phenoarm::core::trainDiagnosisFromFolder("/nonexistent/phenoarm/folder");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("one subfolder per class"), std::string::npos);
  phenoarm::testing::TempDir dir("diagnosis_empty");
  EXPECT_FALSE(phenoarm::core::trainDiagnosisFromFolder(dir.path()).ok());
}

// A colour channel appends columns and leaves the grey ones as they were.
TEST(Diagnosis, ColourChannelAppendsItsColumnsToTheGreyOnes) {
  const auto rgb = simLeaf(77, true, 0.5);
  phenoarm::core::DiagnosisParams grey;
  grey.colour_channel = phenoarm::core::ColourChannel::None;
  phenoarm::core::DiagnosisParams colour = grey;
  colour.colour_channel = phenoarm::core::ColourChannel::Greenness;
  colour.leaf_colour_anomaly = false;
  auto g = phenoarm::core::extractLeafTexture(rgb, grey);
  auto c = phenoarm::core::extractLeafTexture(rgb, colour);
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->feature_names, phenoarm::core::diagnosisFeatureNames(colour));
  // Grey columns twice (grey, greenness) plus mean and std.
  ASSERT_EQ(c->feature_names.size(), 2 * g->feature_names.size() + 2);
  ASSERT_EQ(c->features.size(), g->features.size());
  for (std::size_t w = 0; w < g->features.size(); ++w) {
    ASSERT_EQ(c->features[w].size(), c->feature_names.size());
    for (std::size_t k = 0; k < g->feature_names.size(); ++k)
      EXPECT_EQ(c->features[w][k], g->features[w][k]) << g->feature_names[k];
    // The greenness of a green leaf: above the grey point 1/3, below pure green 1.
    const double mean = c->features[w][c->feature_names.size() - 2];
    EXPECT_GT(mean, 1.0 / 3.0);
    EXPECT_LT(mean, 1.0);
  }
}

// The whole-leaf columns follow the window ones, with the same values on every window of the
// leaf (so a leaf's combined posterior counts them once), and are those of
// leafColourAnomalyFeatures on the segmented leaf.
TEST(Diagnosis, LeafColourAnomalyColumnsAreTheLeafsOnEveryWindow) {
  const auto rgb = simLeaf(78, true, 0.3);
  phenoarm::core::DiagnosisParams without;
  without.colour_channel = phenoarm::core::ColourChannel::Hue;
  without.leaf_colour_anomaly = false;
  phenoarm::core::DiagnosisParams with = without;
  with.leaf_colour_anomaly = true;
  auto w0 = phenoarm::core::extractLeafTexture(rgb, without);
  auto w1 = phenoarm::core::extractLeafTexture(rgb, with);
  ASSERT_TRUE(w0.ok() && w1.ok());
  const auto leaf_names = phenoarm::core::leafColourAnomalyNames(with.colour_channel);
  ASSERT_EQ(w1->feature_names.size(), w0->feature_names.size() + leaf_names.size());
  EXPECT_EQ(w1->feature_names.back(), leaf_names.back());
  auto leaf = phenoarm::core::leafColourAnomalyFeatures(
      phenoarm::core::computeColourChannel(rgb, with.colour_channel), w1->segmentation.mask,
      with.colour_channel);
  ASSERT_TRUE(leaf.ok()) << leaf.error().message;
  ASSERT_GE(w1->features.size(), 2u);
  const std::size_t first = w0->feature_names.size();
  for (const auto& f : w1->features) {
    for (std::size_t k = 0; k < leaf_names.size(); ++k) EXPECT_EQ(f[first + k], (*leaf)[k]);
  }
  // Grey only has no colour channel, hence no whole-leaf columns.
  phenoarm::core::DiagnosisParams grey = with;
  grey.colour_channel = phenoarm::core::ColourChannel::None;
  EXPECT_EQ(phenoarm::core::diagnosisFeatureNames(grey).size(),
            phenoarm::core::textureDescriptorNames(grey.glcm.distances, grey.glcm.angles_rad.size(),
                                                   grey.per_angle_features)
                .size());
}
