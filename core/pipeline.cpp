// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pipeline.h"

#include <chrono>

#include "core/pcd_io.h"

namespace phenoarm::core {
namespace {

using Clock = std::chrono::steady_clock;

/// Accumulates per-stage wall times in milliseconds.
class StageTimer {
 public:
  explicit StageTimer(std::map<std::string, double>& out) : out_(out), start_(Clock::now()), last_(start_) {}
  void lap(const std::string& stage) {
    const Clock::time_point now = Clock::now();
    out_[stage] += std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }
  void total() { out_["total"] = std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }

 private:
  std::map<std::string, double>& out_;
  Clock::time_point start_, last_;
};

void addWarnings(std::vector<std::string>& to, const std::string& stage, const std::vector<std::string>& from) {
  for (const std::string& w : from) to.push_back(stage + ": " + w);
}

Error cancelled() { return makeError(ErrorCode::Cancelled, "processing cancelled; no results were written"); }

}  // namespace

Result<PipelineOutput> runPipeline(const LoadedSession& session, const PipelineParams& params, Progress& progress) {
  PipelineOutput out;
  TraitsDocument& doc = out.traits;
  doc.session_id = session.manifest.id;
  doc.plant_id = session.manifest.plant.id;
  doc.software = std::string("phenoarm ") + PHENOARM_VERSION;
  doc.parameters = pipelineParamsToJson(params);
  std::vector<std::string> warnings;
  StageTimer timer(doc.timing_ms);

  progress.report(0.0, "merging views");
  const LoadedSession* source = &session;
  LoadedSession filtered;
  if (params.remove_flying_pixels) {
    filtered.dir = session.dir;
    filtered.manifest = session.manifest;
    for (std::size_t v = 0; v < session.views.size(); ++v) {
      FlyingPixelResult f = removeFlyingPixels(session.views[v], params.flying_pixels);
      addWarnings(warnings, "view " + std::to_string(v), f.warnings);
      filtered.views.push_back(std::move(f.cloud));
    }
    source = &filtered;
    timer.lap("flying_pixels");
  }
  MergedCloud merged = mergeViews(*source, params.merge);
  doc.points_raw = 0;
  for (const Cloud& view : session.views) doc.points_raw += view.size();
  if (merged.points_base.empty()) warnings.push_back("merge: no valid point in any view; check the camera");
  timer.lap("merge");
  if (progress.cancelled()) return cancelled();

  progress.report(0.2, "removing background");
  CropResult crop = cropToWorkspace(merged, session.manifest.workspace, params.crop);
  addWarnings(warnings, "crop", crop.warnings);
  MergedCloud plant = std::move(crop.plant);
  timer.lap("crop");

  if (params.refine_views_icp) {
    IcpResult icp = refineViewsIcp(crop.in_box, params.icp);
    addWarnings(warnings, "icp", icp.warnings);
    plant = applyViewCorrections(plant, icp.corrections);
    timer.lap("icp");
  }
  if (params.statistical_outlier_removal) {
    OutlierResult sor = removeStatisticalOutliers(plant, params.statistical_outliers);
    addWarnings(warnings, "outliers", sor.warnings);
    plant = std::move(sor.cloud);
    timer.lap("statistical_outliers");
  }
  if (params.radius_outlier_removal) {
    OutlierResult ror = removeRadiusOutliers(plant, params.radius_outliers);
    addWarnings(warnings, "outliers", ror.warnings);
    plant = std::move(ror.cloud);
    timer.lap("radius_outliers");
  }
  if (progress.cancelled()) return cancelled();

  progress.report(0.5, "segmenting stem and leaves");
  const double soil = crop.soil_found ? crop.soil_height_m : session.manifest.workspace.table_height_m;
  StemLeafSegmentation segmentation = segmentStemLeaves(plant, soil, params.segmentation);
  timer.lap("segmentation");
  if (progress.cancelled()) return cancelled();

  progress.report(0.75, "measuring traits");
  const MergedCloud all_samples = mergeViews(session, {});
  doc.traits = measurePlantTraits(plant, segmentation, viewOrigins(session.manifest), params.traits, &all_samples);
  doc.traits.soil_height_m = soil;
  doc.traits.warnings.insert(doc.traits.warnings.begin(), warnings.begin(), warnings.end());
  doc.points_kept = plant.points_base.size();
  timer.lap("traits");

  out.segmented.reserve(plant.points_base.size());
  for (std::size_t i = 0; i < plant.points_base.size(); ++i) {
    const Eigen::Vector3f& p = plant.points_base[i];
    out.segmented.push_back({p.x(), p.y(), p.z(), segmentation.labels[i]});
  }
  timer.total();
  progress.report(1.0, "done");
  return out;
}

Result<TraitsDocument> processSession(const std::filesystem::path& dir, const PipelineParams& params,
                                      Progress& progress) {
  auto session = loadSession(dir);
  if (!session) return session.error();
  auto output = runPipeline(*session, params, progress);
  if (!output) return output.error();
  // The diagnosis comes from the leaf images, which reprocessing the 3D data leaves alone:
  // keep it rather than reset it to not_run (an unreadable old file has nothing to keep).
  if (auto previous = readTraits(dir); previous && previous->diagnosis.call != "not_run")
    output->traits.diagnosis = previous->diagnosis;
  if (auto st = writeLabelledCloudPcd(dir / "results" / "segmented.pcd", output->segmented); !st) return st.error();
  if (auto st = writeTraits(dir, output->traits); !st) return st.error();
  return std::move(output->traits);
}

}  // namespace phenoarm::core
