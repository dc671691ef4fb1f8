// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/plant_traits.h"
#include "core/progress.h"
#include "core/result.h"
#include "core/session.h"
#include "devices/acquisition/dslr_leaf_pose.h"
#include "devices/acquisition/station_config.h"
#include "devices/arm/arm.h"
#include "devices/dslr/dslr.h"

/// The leaf-imaging step of a session: after the 3D model, the arm brings the DSLR to the
/// centre of each of the top leaves and a colour image is recorded for the diagnosis.
namespace phenoarm::devices {

struct LeafImagingOptions {
  /// How many leaves to image, from the top down (the thesis imaged the upper leaves).
  int leaves = 2;
  /// When a chosen leaf cannot be imaged (no frame, out of reach, refused, no image), try the
  /// next lower one, until `leaves` are imaged or none is left: on the simulated station the
  /// pot stands at the edge of the arm's reach, and a lower leaf is a better diagnosis input
  /// than none. false: only the top `leaves` leaves with a frame are tried.
  bool next_lower_when_skipped = true;
  /// Set: image this leaf alone (the GUI's Take color image); `leaves` and
  /// next_lower_when_skipped are then ignored.
  std::optional<int> only_leaf;
  /// Image a leaf again although the manifest holds an image of it: the new image gets a
  /// file name of its own and the earlier one stays (nothing recorded is overwritten).
  bool retake = false;
  /// The DSLR mounting in force; unset: the session's calibration.T_flange_dslr (refused when
  /// that is the identity, which is what a session without a DSLR calibration holds).
  std::optional<core::Pose> T_flange_dslr;
  /// Stand-off, roll, focus-range and tilt search (its T_flange_dslr, keep_out and
  /// tilt_towards_base are replaced by the mounting above, leafImagingSafety's keep-out and
  /// viewpoint_base). Tilts up to 40 deg: the simulated station's pot stands beyond the
  /// wrist's reach (642 mm from the J1 axis), so a level leaf over it cannot be seen along its
  /// normal; 40 deg foreshortens the texture by cos 40 = 0.77 across the tilt.
  DslrPoseOptions pose = [] {
    DslrPoseOptions p;
    p.max_tilt_deg = 40;
    return p;
  }();
  /// Stem keep-out: measured stem radius plus this; kDefaultStemRadiusM when unmeasured.
  double stem_clearance_m = 0.01;
  /// The keep-out reaches this far above the measured plant top (the station keep-out's top
  /// when the height is unmeasured).
  double top_clearance_m = 0.02;
  /// Lowest z of the flange and camera bodies: the station's boxes stop at the pedestal top
  /// (z = 0), but leaves hang below it. Unset: the soil surface (station.plant_base_base.z()).
  std::optional<double> min_body_z_m;
  /// Leaf normals are turned towards this point (base frame): the side the arm comes from,
  /// above its base, so a near-vertical leaf is imaged from the arm's side.
  Eigen::Vector3d viewpoint_base{0.0, 0.0, 0.6};
  std::chrono::milliseconds settle{200};  ///< wait at the leaf before the shot
  /// Moves and captures failing with Timeout, Io or Protocol are tried again this often.
  int retries = 1;
  /// The pose may change by this much during the capture, else the run stops.
  double pose_tolerance_mm = 0.1;
  double pose_tolerance_deg = 0.1;
  /// After the last leaf, move back to the pose the arm had at the start (when its joint
  /// path is safe), out of the plant.
  bool return_to_start = true;
  /// Merged into the manifest's devices.dslr entry (e.g. backend, model).
  core::DeviceInfo dslr_info;
};

/// Stem radius assumed when the stem diameter was not measured: simulated stems are at most
/// about 20 mm thick at the base, so 10 mm plus 10 mm for the tilt and the leaf collars.
inline constexpr double kDefaultStemRadiusM = 0.02;

/// The safety config for imaging leaves, which the planner checks and the arm driver must be
/// given (MelfaClientOptions::safety): the station's boxes grown to hold its workspace crop box
/// (the plant's volume; not in z below min_body_z_m) with their floor at min_body_z_m,
/// the DSLR as the camera body (T_flange_dslr, options.pose.camera_clearance_m), and instead
/// of the plant-wide cylinder (which contains every leaf) one around the stem on the pot axis:
/// measured radius + stem_clearance_m, from the station keep-out's bottom to the measured
/// plant top + top_clearance_m. The ToF camera's body is not checked while imaging leaves.
SafetyConfig leafImagingSafety(const StationConfig& station, const core::PlantTraits& traits,
                               const core::Pose& T_flange_dslr, const LeafImagingOptions& options);

/// What the DSLR pose of a leaf is planned with: the station with leafImagingSafety as its
/// safety config (which the arm driver must be given too) and options.pose with the mounting,
/// that config's stem keep-out and viewpoint_base as the side to tilt towards.
struct LeafImagingPlanner {
  SafetyConfig safety;
  StationConfig station;
  DslrPoseOptions pose;
  DslrLeafPose plan(const LeafTargetFrame& leaf, const JointVector& start_joints) const {
    return planDslrLeafPose(station, leaf, start_joints, pose);
  }
};
LeafImagingPlanner leafImagingPlanner(const StationConfig& station, const core::PlantTraits& traits,
                                      const core::Pose& T_flange_dslr,
                                      const LeafImagingOptions& options);

/// The DSLR mounting imaging uses: options.T_flange_dslr, else the manifest's; InvalidInput
/// when neither is set (the manifest's is the identity), saying to give a calibration.
core::Result<core::Pose> leafImagingMounting(const core::SessionManifest& manifest,
                                             const LeafImagingOptions& options);

/// A leaf chosen for imaging, or passed over.
struct LeafChoice {
  int leaf_index = 0;
  std::optional<LeafTargetFrame> frame;  ///< empty when passed over
  std::string reason;                    ///< why passed over
};

/// The leaf indices in the order imaging takes them: collared leaves top first (leaves are
/// numbered bottom to top), then the whorl leaf.
std::vector<int> leafImagingOrder(const core::PlantTraits& traits);

/// The first `count` leaves in leafImagingOrder that have a centre frame (leafTargetFrame,
/// normals towards viewpoint_base); leaves passed over before the last one chosen are listed
/// too, with the reason (no normal, short skeleton).
std::vector<LeafChoice> chooseLeavesToImage(const core::PlantTraits& traits, int count,
                                            const Eigen::Vector3d& viewpoint_base);

/// Leaf `leaf_index` with its centre frame (as chooseLeavesToImage), or passed over with the
/// reason; InvalidInput when the traits have no such leaf.
core::Result<LeafChoice> chooseLeaf(const core::PlantTraits& traits, int leaf_index,
                                    const Eigen::Vector3d& viewpoint_base);

/// What happened to one leaf.
enum class LeafImageState {
  Imaged,         ///< recorded now
  AlreadyImaged,  ///< the manifest held a diagnosis image of it (an earlier, interrupted run)
  Skipped,        ///< no frame, unreachable, refused or not captured: `message` says why
};

struct LeafImageOutcome {
  int leaf_index = 0;
  LeafImageState state = LeafImageState::Skipped;
  std::string file;                                   ///< relative to the session, when imaged
  core::Pose T_base_flange = core::Pose::Identity();  ///< read back from the arm, when imaged
  double standoff_m = 0;
  double roll_deg = 0;
  double tilt_deg = 0;  ///< of the optical axis from the leaf normal
  std::string message;
};

struct LeafImagingResult {
  /// Ok when the run went through (some leaves may be skipped); else why it stopped
  /// (Cancelled, an arm alarm, a write failure). The manifest holds every image taken either way.
  core::Status status = core::Ok{};
  std::vector<LeafImageOutcome> leaves;  ///< the chosen and passed-over leaves, top first
  int images_recorded = 0;               ///< by this run
  std::vector<std::string> warnings;     ///< e.g. the return move refused
};

/// Images the top leaves of a processed session (results/traits.json): for each chosen leaf,
/// plans the DSLR pose (planDslrLeafPose from the joints the arm has, station with
/// leafImagingSafety), moves there (cancellation stops the move through Arm::requestStop()),
/// settles, reads the reached pose, captures, reads the pose again, writes
/// images/leaf_KK.<png|jpg> atomically (the camera's own JPEG/PNG file unchanged when the
/// backend names one in metadata.source, else the pixels as PNG), appends the manifest's
/// `images` entry (T_base_flange read back, leaf_index, purpose "diagnosis", time) and
/// rewrites session.json atomically, so an interruption never loses or corrupts a recorded
/// image. Unreachable, refused or uncaptured leaves are skipped with the reason and the others
/// imaged (with next_lower_when_skipped, the next lower leaf is tried in their place); already
/// imaged leaves are not imaged again and count towards `leaves`. Stops (status not ok) on
/// cancellation, an arm alarm or lost connection after retries, the arm moving during a shot, or a
/// write failure. Fails before moving with NotFound / InvalidInput when the session or its traits
/// are missing or malformed, or the DSLR mounting is unknown. The arm must be connected with
/// leafImagingSafety as its safety config; progress.cancelled() must be thread-safe.
LeafImagingResult imageLeaves(Arm& arm, Dslr& dslr, const StationConfig& station,
                              const std::filesystem::path& session_dir,
                              const LeafImagingOptions& options, core::Progress& progress);

}  // namespace phenoarm::devices
