// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/outlier_removal.h"
#include "core/plant_traits_measure.h"
#include "core/progress.h"
#include "core/result.h"
#include "core/session.h"
#include "core/stem_leaf_segmentation.h"
#include "core/traits_io.h"
#include "core/view_merge.h"
#include "core/view_registration.h"
#include "core/workspace_crop.h"

namespace phenoarm::core {

/// Every parameter of the 3D pipeline, stage by stage, with the defaults the benchmark chose.
struct PipelineParams {
  bool remove_flying_pixels = true;
  FlyingPixelParams flying_pixels;
  ViewMergeParams merge;
  CropParams crop;
  bool statistical_outlier_removal = true;
  StatisticalOutlierParams statistical_outliers;
  bool radius_outlier_removal = false;
  RadiusOutlierParams radius_outliers;
  bool refine_views_icp = false;
  IcpParams icp;
  SegmentationParams segmentation;
  TraitsParams traits;
};

/// The parameters as JSON (written into traits.json as "parameters"); enums as snake_case
/// names. Generated from the structs by scripts/gen_pipeline_params_json.py.
nlohmann::json pipelineParamsToJson(const PipelineParams& params);

/// Parameters from JSON as pipelineParamsToJson writes it; absent keys keep their defaults.
/// Throws nlohmann::json::exception on a wrong type (callers reading user files catch it).
PipelineParams pipelineParamsFromJson(const nlohmann::json& j);

/// What the pipeline produced for one session.
struct PipelineOutput {
  TraitsDocument traits;      ///< results/traits.json
  LabelledCloud segmented;    ///< results/segmented.pcd: the cleaned cloud, base frame, labelled
};

/// Runs every stage on a loaded session: per-view flying-pixel removal, merge, crop and
/// background removal, outlier removal, optional ICP, stem/leaf segmentation, traits.
/// Never reads truth. Bad data (empty views, nothing in the box, no stem) gives results with
/// warnings and null traits; only cancellation is an error. Re-entrant.
Result<PipelineOutput> runPipeline(const LoadedSession& session, const PipelineParams& params,
                                   Progress& progress);

/// Loads the session in `dir`, runs the pipeline and writes results/traits.json and
/// results/segmented.pcd (each atomically; raw data is never touched). A diagnosis already in
/// traits.json (from the leaf images) is kept. Fails when the session cannot be read or the
/// results cannot be written.
Result<TraitsDocument> processSession(const std::filesystem::path& dir, const PipelineParams& params,
                                      Progress& progress);

}  // namespace phenoarm::core
