// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "core/pipeline.h"

namespace phenoarm::core {
namespace {

TEST(PipelineParamsJson, RecordsEveryStageWithItsValues) {
  const nlohmann::json j = pipelineParamsToJson(PipelineParams{});
  for (const char* stage : {"flying_pixels", "merge", "crop", "statistical_outliers", "radius_outliers", "icp",
                            "segmentation", "traits"}) {
    EXPECT_TRUE(j.contains(stage)) << stage;
  }
  EXPECT_EQ(j.at("statistical_outliers").at("k"), 10);  // the thesis's k
  EXPECT_EQ(j.at("segmentation").at("method"), "robust");
}

TEST(PipelineParamsJson, RoundTripKeepsChangedValues) {
  PipelineParams params;
  params.segmentation.method = SegmentationMethod::Thesis;
  params.statistical_outliers.k = 17;
  params.crop.wall_margin_m = 0.021;
  params.refine_views_icp = !params.refine_views_icp;
  const PipelineParams back = pipelineParamsFromJson(pipelineParamsToJson(params));
  EXPECT_EQ(back.segmentation.method, SegmentationMethod::Thesis);
  EXPECT_EQ(back.statistical_outliers.k, 17);
  EXPECT_DOUBLE_EQ(back.crop.wall_margin_m, 0.021);
  EXPECT_EQ(back.refine_views_icp, params.refine_views_icp);
  // Absent keys keep their defaults.
  EXPECT_EQ(pipelineParamsFromJson(nlohmann::json::object()).statistical_outliers.k, 10);
}

}  // namespace
}  // namespace phenoarm::core
