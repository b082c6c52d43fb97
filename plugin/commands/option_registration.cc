#include "plugin/commands/option_registration.h"

#include "optim/bundle_adjustment.h"

namespace colmapx {

void AddViewGraphOptions(colmap::OptionManager& options, ViewGraphOptions* view_graph) {
  options.AddDefaultOption("ViewGraph.min_num_inliers", &view_graph->min_num_inliers,
                           "verified pairs with fewer inlier matches are left out");
  options.AddDefaultOption("ViewGraph.two_view_sigma_deg_at_100_inliers",
                           &view_graph->two_view_sigma_deg_at_100_inliers,
                           "sigma of a two-view rotation at 100 inliers, degrees (grows as 1 / sqrt(inliers))");
  options.AddDefaultOption("ViewGraph.min_two_view_sigma_deg", &view_graph->min_two_view_sigma_deg, "degrees");
  options.AddDefaultOption("ViewGraph.model_sigma_deg", &view_graph->model_sigma_deg,
                           "sigma of the rotation between two images of one model, degrees");
  options.AddDefaultOption("ViewGraph.default_prior_sigma_deg", &view_graph->default_prior_sigma_deg,
                           "sigma of a prior stored without one, degrees");
  options.AddDefaultOption("ViewGraph.use_two_view_geometries", &view_graph->use_two_view_geometries);
  options.AddDefaultOption("ViewGraph.use_models", &view_graph->use_models);
  options.AddDefaultOption("ViewGraph.use_rotation_priors", &view_graph->use_rotation_priors);
  options.AddDefaultOption("ViewGraph.drop_contradicted_priors", &view_graph->drop_contradicted_priors,
                           "leave out network priors claiming an overlap that matching contradicts or never checked");
  options.AddDefaultOption("ViewGraph.num_threads", &view_graph->num_threads,
                           "threads decomposing the two-view geometries; -1: all");
}

void AddRotationAveragingOptions(colmap::OptionManager& options, RotationAveragingOptions* averaging) {
  options.AddDefaultOption("RotationAveraging.max_num_l1_iterations", &averaging->max_num_l1_iterations);
  options.AddDefaultOption("RotationAveraging.max_num_robust_iterations", &averaging->max_num_robust_iterations);
  options.AddDefaultOption("RotationAveraging.robust_scale_sigmas", &averaging->robust_scale_sigmas,
                           "Geman-McClure scale, in units of each edge's sigma");
  options.AddDefaultOption("RotationAveraging.step_convergence_rad", &averaging->step_convergence_rad,
                           "a stage stops when the mean rotation update is below this, radians");
  options.AddDefaultOption("RotationAveraging.refine_with_ceres", &averaging->refine_with_ceres);
  options.AddDefaultOption("RotationAveraging.ceres_loss_scale_sigmas", &averaging->ceres_loss_scale_sigmas,
                           "Cauchy scale, in units of each edge's sigma");
  options.AddDefaultOption("RotationAveraging.ceres_max_num_iterations", &averaging->ceres_max_num_iterations);
  options.AddDefaultOption("RotationAveraging.max_edge_error_deg", &averaging->max_edge_error_deg,
                           "an edge is an outlier above max(this, outlier_sigma_multiple * sigma), degrees");
  options.AddDefaultOption("RotationAveraging.outlier_sigma_multiple", &averaging->outlier_sigma_multiple);
  options.AddDefaultOption("RotationAveraging.num_threads", &averaging->num_threads, "-1: all");
  options.AddDefaultOption("RotationAveraging.max_direct_solver_images", &averaging->max_direct_solver_images,
                           "above this many images the linear systems are solved iteratively");
}

void AddPriorPairSelectionOptions(colmap::OptionManager& options, PriorPairSelectionOptions* selection) {
  options.AddDefaultOption("PriorPairs.min_num_inliers", &selection->min_num_inliers,
                           "verified pairs with this many inliers already link two images");
  options.AddDefaultOption("PriorPairs.name_order_window", &selection->name_order_window,
                           "candidates at most this many positions apart in name order");
  options.AddDefaultOption("PriorPairs.max_pairs_per_component_pair", &selection->max_pairs_per_component_pair);
  options.AddDefaultOption("PriorPairs.max_pairs_per_unregistered_image", &selection->max_pairs_per_unregistered_image);
  options.AddDefaultOption("PriorPairs.max_pairs", &selection->max_pairs);
}

namespace {

void AddManhattanFrameOptions(colmap::OptionManager& options, ImageManhattanFrameOptions* image,
                              GroupManhattanFrameOptions* group) {
  options.AddDefaultOption("Manhattan.min_segment_length_fraction", &image->min_segment_length_fraction,
                           "line segments shorter than this share of the image's larger side are left out");
  ManhattanFrameOptions* frame = &image->frame;
  options.AddDefaultOption("Manhattan.max_images_per_part", &image->max_images_per_part,
                           "images analyzed per part to be bridged (those of pairs across first)");
  options.AddDefaultOption("Manhattan.num_threads", &image->num_threads, "images analyzed at once; -1: all");
  options.AddDefaultOption("Manhattan.inlier_angle_deg", &frame->inlier_angle_deg,
                           "largest angle between a segment's plane and its direction, degrees");
  options.AddDefaultOption("Manhattan.endpoint_error_px", &frame->endpoint_error_px,
                           "segment endpoint error: a segment's tolerance is 2 x this / its length");
  options.AddDefaultOption("Manhattan.num_hypotheses", &frame->num_hypotheses, "RANSAC hypotheses per image");
  options.AddDefaultOption("Manhattan.max_vertical_tilt_deg", &frame->max_vertical_tilt_deg,
                           "one direction within this of the image's vertical; 90: no upright prior");
  options.AddDefaultOption("Manhattan.min_segments_per_direction", &frame->min_segments_per_direction,
                           "inlier segments needed on two of the three directions");
  options.AddDefaultOption("Manhattan.min_inlier_length_fraction", &frame->min_inlier_length_fraction);
  options.AddDefaultOption("Manhattan.agreement_deg", &group->agreement_deg,
                           "an image's frame agrees with its model's within this angle");
  options.AddDefaultOption("Manhattan.min_agreeing_images", &group->min_agreeing_images);
  options.AddDefaultOption("Manhattan.min_agreeing_fraction", &group->min_agreeing_fraction);
  options.AddDefaultOption("Manhattan.min_sigma_deg", &group->min_sigma_deg,
                           "the smallest sigma a model's frame is given, degrees");
  options.AddDefaultOption("Manhattan.max_up_angle_deg", &group->max_up_angle_deg,
                           "a model's frame has an up direction within this of its images' mean up vector");
}

}  // namespace

void AddModelBridgingOptions(colmap::OptionManager& options, ModelBridgingOptions* bridging) {
  AddViewGraphOptions(options, &bridging->view_graph);
  AddRotationAveragingOptions(options, &bridging->rotation_averaging);
  BridgeDecisionOptions* decision = &bridging->decision;
  options.AddDefaultOption("Bridging.max_rotation_sigma_deg", &decision->max_rotation_sigma_deg,
                           "bridge two parts only when the consensus rotation across has at most this sigma, degrees");
  options.AddDefaultOption("Bridging.min_inlier_fraction", &decision->min_inlier_fraction,
                           "... and at least this share of the image pairs across agree with it");
  options.AddDefaultOption("Bridging.force", &decision->force,
                           "bridge refused parts anyway (marked as forced in bridges.json and the summary)");
  options.AddDefaultOption("Bridging.consensus_inlier_sigma_multiple", &decision->consensus.inlier_sigma_multiple,
                           "a pair agrees when within this many of its sigmas of the consensus");
  options.AddDefaultOption("Bridging.consensus_robust_scale_sigmas", &decision->consensus.robust_scale_sigmas,
                           "Cauchy scale of the consensus, in each pair's sigmas");
  options.AddDefaultOption("Bridging.consensus_max_num_iterations", &decision->consensus.max_num_iterations);
  options.AddDefaultOption("Bridging.use_pose_priors", &bridging->use_pose_priors,
                           "place models by their images' position priors (images.prior_tx/ty/tz)");
  options.AddDefaultOption("Bridging.min_pose_priors_per_model", &bridging->min_pose_priors_per_model);
  options.AddDefaultOption("Bridging.use_weak_matches", &bridging->use_weak_matches,
                           "place models through raw matches with a placed image (direction + shared points)");
  options.AddDefaultOption("Bridging.min_weak_matches", &bridging->weak_matches.min_matches,
                           "raw matches of an image pair to try it");
  options.AddDefaultOption("Bridging.weak_match_max_pairs_tried", &bridging->weak_matches.max_pairs_tried);
  options.AddDefaultOption("Bridging.weak_match_max_error_deg",
                           &bridging->weak_matches.translation.max_epipolar_error_deg,
                           "epipolar error of an inlier, degrees");
  options.AddDefaultOption("Bridging.weak_match_min_inliers", &bridging->weak_matches.translation.min_inliers);
  options.AddDefaultOption("Bridging.weak_match_max_iterations", &bridging->weak_matches.translation.max_iterations,
                           "RANSAC iterations");
  options.AddDefaultOption("Bridging.bundle_adjust", &bridging->bundle_adjust,
                           "prior-aware bundle adjustment at the end");
  options.AddDefaultOption("Bridging.use_manhattan_frames", &bridging->use_manhattan_frames,
                           "candidate rotations of each bridge from the images' Manhattan frames (line segments)");
  options.AddDefaultOption("Bridging.min_candidate_probability", &decision->candidate_vote.min_probability,
                           "bridge with candidates only when the pairs across give one this posterior probability");
  options.AddDefaultOption("Bridging.candidate_outlier_probability", &decision->candidate_vote.outlier_probability,
                           "in the candidates' vote, the chance that a pair across says nothing");
  options.AddDefaultOption("Bridging.no_overlap_prior_weight", &decision->candidate_vote.no_overlap_prior_weight,
                           "in the candidates' vote, the weight of a network prior that claims no overlap");
  options.AddDefaultOption("Bridging.small_overlap_prior_weight", &decision->candidate_vote.small_overlap_prior_weight,
                           "... and of one that claims small overlap (45-90 deg)");
  AddManhattanFrameOptions(options, &bridging->manhattan, &decision->group_frame);
}

void AddViewGraphAnalysisOptions(colmap::OptionManager& options, ViewGraphAnalysisOptions* analysis) {
  options.AddDefaultOption("min_num_inliers", &analysis->min_num_inliers,
                           "verified pairs with fewer inliers never link images in the mapper");
}

void AddRotationPriorExportOptions(colmap::OptionManager& options, RotationPriorExportOptions* exporting) {
  options.AddDefaultOption("format", &exporting->format, "glomap, 1dsfm, g2o or json");
  options.AddDefaultOption("default_sigma_deg", &exporting->default_sigma_deg,
                           "for priors without sigma where the format needs one (g2o), degrees");
}

void AddRotationPriorImportOptions(colmap::OptionManager& options, RotationPriorImportOptions* importing) {
  options.AddDefaultOption("format", &importing->format, "glomap, 1dsfm, g2o or json");
  options.AddDefaultOption("source", &importing->source, "source written for priors that name none");
}

void AddBridgedModelAdjustmentOptions(colmap::OptionManager& options) {
  options.bundle_adjustment->solver_options.function_tolerance = 1e-6;
  options.AddBundleAdjustmentOptions();
}

}  // namespace colmapx
