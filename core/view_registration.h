// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.h"
#include "core/view_merge.h"

namespace phenoarm::core {

/// ICP variant: point-to-plane converges in fewer iterations on the smooth leaf and pot
/// surfaces; point-to-point needs no normals.
enum class IcpMethod { PointToPlane, PointToPoint };

/// How refineViewsIcp aligns the views of a merged cloud. Lengths in metres.
struct IcpParams {
  /// The view the others are aligned to; -1: the middle one of the views present (the
  /// front view of the usual right-middle-left arc, which overlaps both others).
  int reference_view = -1;
  IcpMethod method = IcpMethod::PointToPlane;
  /// Only points of at least this confidence take part: partly mixed pixels (a leaf edge in
  /// front of another leaf, the rim's edge against the soil) sit differently in each view
  /// and would pull the views apart. 0 uses every point.
  float min_confidence = 0.8f;
  /// Pairs farther apart than this are not correspondences. Wider than the arm's pose error
  /// (a few mm) plus the range noise (about 4 mm at 0.8 m), narrower than a leaf gap.
  double max_correspondence_m = 0.02;
  int max_iterations = 10;
  /// Converged when an iteration moves the view less than both of these.
  double convergence_translation_m = 1e-4;
  double convergence_rotation_rad = 1e-4;
  /// Standard deviations of the arm pose's error (arm accuracy plus hand-eye calibration):
  /// the prior of the point-to-plane estimate, which keeps directions the overlap cannot
  /// fix (a turn about a round pot's axis, a slide along the soil) where the arm put them.
  /// The rotation prior is the tighter: left free, the noisy overlap of thin leaves turns a
  /// side view by 1-7 degrees about the vertical even from the exact pose (simulated V2-V5
  /// plants, SR4000 noise); at 0.5 degrees such drift stays under ~2 mm while a 5 mm,
  /// 1 degree pose error is still cut to about 40 %.
  double prior_translation_m = 0.005;
  double prior_rotation_rad = 0.0087;  ///< about 0.5 degrees
  /// Radius of the plane fits giving each point's normal (ICP pairs need agreeing normals):
  /// about three SR4000 pixels at 0.8 m.
  double normal_radius_m = 0.01;
  /// Corrections larger than these are implausible for an arm and are rejected.
  double max_correction_translation_m = 0.03;
  double max_correction_rotation_rad = 0.09;  ///< about 5 degrees
  /// Fewer correspondences than this: the view is left as it is.
  std::size_t min_overlap_points = 30;
  /// A correction is kept only if it lowers the view's overlap metric by this fraction.
  /// ICP lowers the metric a little even from the exact pose (by fitting noise, up to ~4 %
  /// on simulated plants); a real 5 mm, 1 degree error lowers it by 5-30 %.
  double min_relative_improvement = 0.05;
  /// At most this many points of each view (a hashed sample) are aligned and measured; ICP
  /// time grows with it. 400 of the ~1000 a view has in the crop box do about as well as all.
  std::size_t max_icp_points = 400;
};

/// What ICP did to one view.
struct ViewCorrection {
  int view = 0;
  /// p_refined = T_refined_original * p, both in the base frame; identity if not accepted.
  Pose T_refined_original = Pose::Identity();
  Pose T_icp = Pose::Identity();  ///< what ICP found, accepted or not
  bool accepted = false;
  bool converged = false;
  int iterations = 0;
  /// Fraction of the view's ICP points (confident, sampled) paired in the last iteration, and
  /// the RMS distance of those pairs (point-to-plane: along the normal), metres.
  double fitness = 0.0;
  double rmse_m = 0.0;
  /// Median distance from the view's sampled points to their nearest reference point, over the
  /// points closer than max_correspondence_m (the overlap), and how many those are:
  /// with the arm's pose, and with the correction ICP found (T_icp, whether accepted or
  /// not), metres.
  double metric_before_m = 0.0;
  double metric_after_m = 0.0;
  std::size_t overlap_before = 0;
  std::size_t overlap_after = 0;
};

/// The refined cloud and the per-view corrections.
struct IcpResult {
  MergedCloud cloud;  ///< the input with the accepted corrections applied
  int reference_view = -1;
  /// Per view index (0 .. largest view index): the correction applied, identity for the
  /// reference, rejected corrections and absent views.
  std::vector<Pose> corrections;
  std::vector<ViewCorrection> views;  ///< one per aligned (non-reference) view
  /// The overlap metric (see ViewCorrection) pooled over all aligned views, before and
  /// after the accepted corrections; after <= before always holds.
  double metric_before_m = 0.0;
  double metric_after_m = 0.0;
  std::vector<std::string> warnings;
};

/// Refines the arm's view poses: each view is aligned to the reference view by ICP
/// (Besl & McKay 1992; point-to-plane after Chen & Medioni 1992, linearised, with the arm's
/// pose as a prior, where the classic method has none), and a correction is kept only when
/// it lowers the view's nearest-neighbour overlap metric by min_relative_improvement,
/// shrinks its overlap by at most 3 % and stays within the plausible bounds; if the pooled
/// metric would still get worse, every correction is dropped. So the merge is never worse,
/// by that metric, than the arm poses alone. Run it on a cloud with structure in all
/// directions (e.g. the crop box with the pot, CropResult::in_box) and apply the corrections
/// to others with applyViewCorrections. Needs view_index. Fewer than two views, an unknown
/// reference or too little overlap give identity corrections with a warning. Re-entrant.
IcpResult refineViewsIcp(const MergedCloud& cloud, const IcpParams& params = {});

/// `cloud` with each point moved by corrections[view_index] (views without an entry stay).
MergedCloud applyViewCorrections(const MergedCloud& cloud, const std::vector<Pose>& corrections);

}  // namespace phenoarm::core
