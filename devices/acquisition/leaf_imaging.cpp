// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/acquisition/leaf_imaging.h"
#include "devices/acquisition/watched_motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <functional>
#include <utility>

#include "core/file_io.h"
#include "core/image_io.h"
#include "core/traits_io.h"
#include "core/units.h"
#include "core/utc_time.h"

namespace phenoarm::devices {

namespace fs = std::filesystem;
using core::ErrorCode;
using core::makeError;

namespace {

constexpr const char* kPurpose = "diagnosis";

double angleDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * core::kDegPerRad;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The camera's own file when the backend kept one we may copy unchanged (the session format
/// wants images as the camera wrote them), else nothing: the pixels are written as PNG.
std::optional<fs::path> cameraFile(const DslrImage& image) {
  if (image.metadata.source.empty()) return std::nullopt;
  const fs::path source = image.metadata.source;
  const std::string ext = lower(source.extension().string());
  std::error_code ec;
  if ((ext == ".jpg" || ext == ".jpeg" || ext == ".png") && fs::is_regular_file(source, ec))
    return source;
  return std::nullopt;
}

/// images/leaf_KK<ext> with the lowest KK that neither the manifest nor the folder uses.
std::string nextImageName(const fs::path& dir, const core::SessionManifest& m,
                          const std::string& ext) {
  for (int k = 0;; ++k) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "leaf_%02d", k);
    bool used = false;
    for (const core::ImageRecord& r : m.images) used = used || fs::path(r.file).stem() == stem;
    std::error_code ec;
    for (const char* e : {".png", ".jpg", ".jpeg"})
      used = used || fs::exists(dir / "images" / (std::string(stem) + e), ec);
    if (!used) return std::string("images/") + stem + ext;
  }
}

/// Writes the image atomically: a temporary file in images/, then the rename.
core::Status writeLeafImage(const fs::path& dir, const std::string& rel, const DslrImage& image) {
  const fs::path target = dir / rel;
  if (const auto source = cameraFile(image)) {
    auto bytes = core::readWholeFile(*source);
    if (!bytes) return bytes.error();
    return core::writeFileAtomically(target, *bytes);
  }
  // writeImage picks the format by the extension, so the temporary name ends in .png too.
  const fs::path tmp = target.parent_path() / ("." + target.stem().string() + ".partial.png");
  if (auto s = core::writeImage(tmp, image.rgb); !s) return s;
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return makeError(ErrorCode::Io, "Cannot rename " + tmp.string() + " to " + target.string() +
                                        ": " + ec.message() + "; check the session folder.");
  }
  return core::Ok{};
}

}  // namespace

SafetyConfig leafImagingSafety(const StationConfig& station, const core::PlantTraits& traits,
                               const core::Pose& T_flange_dslr, const LeafImagingOptions& options) {
  SafetyConfig s = station.safety;
  s.T_flange_camera = T_flange_dslr;
  s.camera_clearance_m = options.pose.camera_clearance_m;
  // The working-volume boxes (the thesis's, made for the wrist centre: x <= 642 mm) leave out
  // the plant beyond them, which the DSLR must enter: they grow to hold the station's crop box
  // around the plant, and their floor drops to the soil; the stem keep-out below keeps the
  // bodies off the stem.
  const double floor = options.min_body_z_m.value_or(station.plant_base_base.z());
  for (SafetyBox* b : {&s.flange_box, &s.camera_box}) {
    const core::Workspace& w = station.workspace;
    if (w.crop_max_base.x() > w.crop_min_base.x()) {
      b->min_m.head<2>() = b->min_m.head<2>().cwiseMin(w.crop_min_base.head<2>());
      b->max_m = b->max_m.cwiseMax(w.crop_max_base);
    }
    b->min_m.z() = std::min(b->min_m.z(), floor);
  }
  KeepOutCylinder& k = s.plant;  // keeps the station's axis and bottom
  k.radius_m = traits.stem_diameter_m ? *traits.stem_diameter_m / 2 + options.stem_clearance_m
                                      : kDefaultStemRadiusM;
  if (traits.plant_height_m)
    k.z_max_m = traits.soil_height_m + *traits.plant_height_m + options.top_clearance_m;
  return s;
}

LeafImagingPlanner leafImagingPlanner(const StationConfig& station, const core::PlantTraits& traits,
                                      const core::Pose& T_flange_dslr,
                                      const LeafImagingOptions& options) {
  LeafImagingPlanner p;
  p.safety = leafImagingSafety(station, traits, T_flange_dslr, options);
  p.station = station;
  p.station.safety = p.safety;
  p.pose = options.pose;
  p.pose.T_flange_dslr = T_flange_dslr;
  p.pose.keep_out = p.safety.plant;
  p.pose.tilt_towards_base = options.viewpoint_base;
  return p;
}

core::Result<core::Pose> leafImagingMounting(const core::SessionManifest& manifest,
                                             const LeafImagingOptions& options) {
  if (options.T_flange_dslr) return *options.T_flange_dslr;
  if (manifest.calibration.T_flange_dslr.isApprox(core::Pose::Identity(), 1e-12))
    return makeError(ErrorCode::InvalidInput,
                     "The session records no DSLR mounting (calibration.T_flange_dslr is the "
                     "identity); give the calibration in force (a phenoarm.calibration/1 file).");
  return manifest.calibration.T_flange_dslr;
}

std::vector<int> leafImagingOrder(const core::PlantTraits& traits) {
  // The whorl last: rolled and seen narrow, its image often holds too little blade for a
  // texture window, so it is imaged only when no other leaf can be.
  std::vector<std::pair<bool, int>> order;  // (collared, index), largest first
  for (const core::LeafTraits& l : traits.leaves) order.emplace_back(!l.whorl, l.index);
  std::stable_sort(order.begin(), order.end(), std::greater<>());
  std::vector<int> indices;
  for (const auto& [collared, index] : order) indices.push_back(index);
  return indices;
}

std::vector<LeafChoice> chooseLeavesToImage(const core::PlantTraits& traits, int count,
                                            const Eigen::Vector3d& viewpoint_base) {
  std::vector<LeafChoice> out;
  int chosen = 0;
  for (const int index : leafImagingOrder(traits)) {
    if (chosen >= count) break;
    LeafChoice c = *chooseLeaf(traits, index, viewpoint_base);  // the index is the traits'
    if (c.frame) ++chosen;
    out.push_back(std::move(c));
  }
  return out;
}

core::Result<LeafChoice> chooseLeaf(const core::PlantTraits& traits, int leaf_index,
                                    const Eigen::Vector3d& viewpoint_base) {
  const auto leaf = std::find_if(traits.leaves.begin(), traits.leaves.end(),
                                 [&](const core::LeafTraits& l) { return l.index == leaf_index; });
  if (leaf == traits.leaves.end())
    return makeError(ErrorCode::InvalidInput,
                     "The session has no leaf " + std::to_string(leaf_index) + " (it has " +
                         std::to_string(traits.leaves.size()) + "); choose one of its leaves.");
  LeafFrameOptions frame_options;
  frame_options.viewpoint_base = viewpoint_base;
  LeafChoice c;
  c.leaf_index = leaf_index;
  auto frame = leafTargetFrame(*leaf, frame_options);
  if (frame)
    c.frame = *frame;
  else
    c.reason = "Leaf " + std::to_string(leaf_index) + " passed over: " + frame.error().message;
  return c;
}

LeafImagingResult imageLeaves(Arm& arm, Dslr& dslr, const StationConfig& station,
                              const fs::path& session_dir, const LeafImagingOptions& options,
                              core::Progress& progress) {
  // New work: a stop requested before it must not cancel it (as acquireSession).
  arm.clearStop();
  LeafImagingResult result;
  auto fail = [&](core::Error e) {
    result.status = std::move(e);
    return result;
  };
  if (options.leaves < 1)
    return fail(makeError(ErrorCode::InvalidInput, "Image at least one leaf (leaves >= 1)."));
  auto manifest = core::readSessionManifest(session_dir);
  if (!manifest) return fail(manifest.error());
  auto traits = core::readTraits(session_dir);
  if (!traits) {
    core::Error e = traits.error();
    if (e.code == ErrorCode::NotFound)
      e.message += "; the leaves are found by processing: run 'phenoarm-cli process " +
                   session_dir.string() + "' first.";
    return fail(std::move(e));
  }
  auto mounting = leafImagingMounting(*manifest, options);
  if (!mounting) return fail(mounting.error());
  const LeafImagingPlanner planner = leafImagingPlanner(station, traits->traits, *mounting, options);
  const SafetyConfig& safety = planner.safety;
  if (!options.dslr_info.empty())
    for (const auto& [key, value] : options.dslr_info) manifest->devices["dslr"][key] = value;

  const int wanted = options.only_leaf ? 1 : options.leaves;
  std::vector<LeafChoice> choices;
  if (options.only_leaf) {
    auto one = chooseLeaf(traits->traits, *options.only_leaf, options.viewpoint_base);
    if (!one) return fail(one.error());
    choices.push_back(std::move(*one));
  } else {
    choices = chooseLeavesToImage(
        traits->traits,
        options.next_lower_when_skipped ? static_cast<int>(traits->traits.leaves.size()) : wanted,
        options.viewpoint_base);
  }
  const auto start_pose = arm.readPose();
  const auto start_joints = arm.readJoints();
  if (!start_pose || !start_joints) {
    const core::Error& e = start_pose ? start_joints.error() : start_pose.error();
    return fail(makeError(e.code, "Reading where the arm stands failed: " + e.message));
  }

  const auto planned = static_cast<double>(wanted);
  int have = 0;  // imaged now or before
  double done = 0;
  bool moved_any = false;
  auto keptNote = [&] {
    const int n = result.images_recorded;
    return " " + std::to_string(n) + (n == 1 ? " image" : " images") + " recorded by this run " +
           (n == 1 ? "is" : "are") + " in " + (session_dir / "session.json").string() + ".";
  };
  auto stopWith = [&](core::Error e) {
    e.message += keptNote();
    return fail(std::move(e));
  };
  auto cancelled = [&](const std::string& where) {
    return stopWith(makeError(ErrorCode::Cancelled, "Leaf imaging cancelled " + where + "."));
  };

  for (const LeafChoice& choice : choices) {
    if (have >= wanted) break;
    LeafImageOutcome o;
    o.leaf_index = choice.leaf_index;
    const std::string label = "Leaf " + std::to_string(choice.leaf_index);
    if (!choice.frame) {
      o.message = choice.reason;
      result.leaves.push_back(o);
      continue;
    }
    auto skip = [&](const std::string& why) {
      o.message = label + " skipped: " + why;
      result.leaves.push_back(o);
      if (!options.next_lower_when_skipped) done += 1;  // else a lower leaf takes its place
    };
    const auto earlier = std::find_if(
        manifest->images.begin(), manifest->images.end(), [&](const core::ImageRecord& r) {
          return r.purpose == kPurpose && r.leaf_index == choice.leaf_index;
        });
    if (earlier != manifest->images.end() && !options.retake) {
      o.state = LeafImageState::AlreadyImaged;
      o.file = earlier->file;
      o.T_base_flange = earlier->T_base_flange;
      o.message = label + " already imaged in " + earlier->file + ".";
      result.leaves.push_back(o);
      done += 1;
      ++have;
      continue;
    }
    auto report = [&](double within, const std::string& step) {
      progress.report((done + within) / planned, label + ": " + step);
    };
    if (progress.cancelled()) return cancelled("before " + label);

    report(0.0, "planning");
    auto joints = arm.readJoints();
    if (!joints)
      return stopWith(makeError(joints.error().code, label + ": reading the arm's joints failed: " +
                                                         joints.error().message));
    const DslrLeafPose plan = planner.plan(*choice.frame, *joints);
    if (!plan.reachable()) {
      skip(plan.reason);
      continue;
    }

    report(0.1, "moving");
    MoveOptions move;
    move.configuration = configurationOf(*plan.joints);
    moved_any = true;
    const core::Status moved =
        watchedMoveWithRetries(arm, plan.T_base_flange, move, options.retries, progress);
    if (!moved) {
      if (moved.error().code == ErrorCode::Cancelled || progress.cancelled())
        return cancelled("while moving to " + label + " (" + moved.error().message + ")");
      if (moved.error().code == ErrorCode::InvalidInput) {
        skip("the arm driver refused the pose: " + moved.error().message);
        continue;
      }
      return stopWith(
          makeError(moved.error().code, label + ": the move failed: " + moved.error().message));
    }
    report(0.5, "settling");
    if (!settleUnlessCancelled(options.settle, progress)) return cancelled("while settling at " + label);

    report(0.6, "capturing");
    auto before = arm.readPose();
    if (!before)
      return stopWith(makeError(before.error().code, label + ": reading the reached pose failed: " +
                                                         before.error().message));
    auto image = dslr.capture();
    for (int attempt = 0; !image && isRetryableArmError(image.error().code) && attempt < options.retries;
         ++attempt)
      image = dslr.capture();
    if (!image) {
      skip("the DSLR (" + dslr.describe() + ") did not deliver an image: " + image.error().message);
      continue;
    }
    auto after = arm.readPose();
    if (!after)
      return stopWith(
          makeError(after.error().code,
                    label + ": reading the pose after the shot failed: " + after.error().message));
    const double shift_mm = (after->translation() - before->translation()).norm() * core::kMmPerM;
    const double turn_deg = angleDeg(*before, *after);
    if (shift_mm > options.pose_tolerance_mm || turn_deg > options.pose_tolerance_deg) {
      char buf[220];
      std::snprintf(buf, sizeof buf,
                    "%s: the arm moved %.2f mm / %.2f deg during the shot, so the image has no "
                    "single pose; check that nothing else drives the arm, then image again.",
                    label.c_str(), shift_mm, turn_deg);
      return stopWith(makeError(ErrorCode::Device, buf));
    }

    // The image file first, then the manifest that names it: a crash in between leaves an
    // unlisted file, never a listed one that is missing.
    report(0.9, "writing");
    const auto source = cameraFile(*image);
    const std::string ext =
        source ? lower(source->extension().string()) == ".png" ? ".png" : ".jpg" : ".png";
    core::ImageRecord record;
    record.file = nextImageName(session_dir, *manifest, ext);
    record.T_base_flange = *before;
    record.leaf_index = choice.leaf_index;
    record.purpose = kPurpose;
    record.time = core::utcNow(true);
    record.extra["standoff_m"] = plan.standoff_m;
    record.extra["roll_deg"] = plan.roll_deg;
    record.extra["tilt_deg"] = plan.tilt_deg;
    if (auto s = writeLeafImage(session_dir, record.file, *image); !s)
      return stopWith(makeError(s.error().code, label + ": " + s.error().message));
    manifest->images.push_back(record);
    if (auto s = core::writeSessionManifest(session_dir, *manifest); !s) {
      manifest->images.pop_back();
      return stopWith(makeError(s.error().code, label + ": " + s.error().message));
    }
    ++result.images_recorded;
    o.state = LeafImageState::Imaged;
    o.file = record.file;
    o.T_base_flange = *before;
    o.standoff_m = plan.standoff_m;
    o.roll_deg = plan.roll_deg;
    o.tilt_deg = plan.tilt_deg;
    result.leaves.push_back(o);
    done += 1;
    ++have;
  }

  if (options.return_to_start && moved_any && !progress.cancelled()) {
    progress.report(1.0, "moving back");
    auto joints = arm.readJoints();
    double at = 0;
    const TargetVerdict path =
        joints ? checkJointPath(safety, *joints, *start_joints, at) : TargetVerdict{};
    MoveOptions back;
    back.configuration = configurationOf(*start_joints);
    if (!joints) {
      result.warnings.push_back("Not moved back: reading the joints failed: " +
                                joints.error().message);
    } else if (path.problem != ViewProblem::None) {
      result.warnings.push_back("Not moved back to the start pose: its joint path is unsafe (" +
                                path.message + "); move the arm out of the plant by hand.");
    } else if (auto s = watchedMoveWithRetries(arm, *start_pose, back, options.retries, progress); !s) {
      if (s.error().code == ErrorCode::Cancelled || progress.cancelled())
        return cancelled("while moving back to the start pose");
      result.warnings.push_back("Moving back to the start pose failed: " + s.error().message);
    }
  }
  progress.report(1.0, "done");
  return result;
}

}  // namespace phenoarm::devices
