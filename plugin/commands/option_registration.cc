#include "plugin/commands/option_registration.h"

#include "base/image_reader.h"
#include "feature/sift.h"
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
                           "leave out network priors claiming an overlap that failed matching contradicts");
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
  AddManhattanFrameOptions(options, &bridging->manhattan, &decision->group_frame);
}

void AddViewGraphAnalysisOptions(colmap::OptionManager& options, ViewGraphAnalysisOptions* analysis) {
  options.AddDefaultOption("min_num_inliers", &analysis->min_num_inliers,
                           "verified pairs with fewer inliers never link images in the mapper");
}

void AddRotationPriorEstimationOptions(colmap::OptionManager& options, RotationPriorEstimationOptions* estimation) {
  options.AddDefaultOption("weights", &estimation->weights, "rotation network weights; default: the shipped weights");
  options.AddDefaultOption("PriorEstimation.batch_size", &estimation->batch_size, "pairs per forward pass");
  options.AddDefaultOption("PriorEstimation.num_threads", &estimation->num_threads, "LibTorch threads; -1: all");
  options.AddDefaultOption("PriorEstimation.overwrite", &estimation->overwrite,
                           "replace stored priors from other sources (imported, surveyed) too");
  options.AddDefaultOption("PriorEstimation.precision", &estimation->precision,
                           "the network's inference: fp32, or bf16 (docs/experiments.md)");
}

void AddPriorShardingOptions(colmap::OptionManager& options, RotationPriorEstimationOptions* estimation) {
  options.AddDefaultOption("PriorEstimation.num_shards", &estimation->num_shards,
                           "jobs the pairs are split over (a Slurm array, an Indexed Job)");
  options.AddDefaultOption("PriorEstimation.shard_index", &estimation->shard_index, "this job's shard, from 0");
  options.AddDefaultOption("PriorEstimation.output_path", &estimation->output_path,
                           "write this job's shard folder here instead of into the database");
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

void AddBridgedReconstructionOptions(colmap::OptionManager& options, BridgedReconstructionOptions* reconstruction) {
  options.image_reader->single_camera = true;
  options.sift_extraction->use_gpu = false;
  options.sift_matching->use_gpu = false;
  options.AddExtractionOptions();
  options.AddExhaustiveMatchingOptions();
  options.AddMapperOptions();
  AddBridgedModelAdjustmentOptions(options);
  options.AddDefaultOption("camera_model", &reconstruction->camera_model, "shorthand for ImageReader.camera_model");
  options.AddDefaultOption("camera_params", &reconstruction->camera_params,
                           "shorthand for ImageReader.camera_params: known intrinsics, e.g. fx,fy,cx,cy for PINHOLE");
  options.AddDefaultOption("num_threads", &reconstruction->num_threads,
                           "shorthand for the stock stages' num_threads; 0: each stage's own");
  options.AddDefaultOption("ground_truth_path", &reconstruction->ground_truth_path,
                           "a sparse model to report rotation errors against");
  AddPriorPairSelectionOptions(options, &reconstruction->pair_selection);
  AddRotationPriorEstimationOptions(options, &reconstruction->prior_estimation);
  AddModelBridgingOptions(options, &reconstruction->bridging);
}

void AddImagePairRotationOptions(colmap::OptionManager& options, ImagePairRotationOptions* estimation) {
  options.AddDefaultOption("weights", &estimation->weights, "default: the shipped weights");
  options.AddDefaultOption("focal_length1", &estimation->focal_length1, "pixels; 0: unknown");
  options.AddDefaultOption("focal_length2", &estimation->focal_length2, "pixels; 0: unknown");
  options.AddDefaultOption("num_threads", &estimation->num_threads, "LibTorch threads; -1: all");
}

void AddAttentionMapOptions(colmap::OptionManager& options, AttentionMapOptions* attention) {
  options.AddDefaultOption("weights", &attention->weights, "default: the shipped weights");
  options.AddDefaultOption("focal_length1", &attention->focal_length1, "pixels; 0: unknown");
  options.AddDefaultOption("focal_length2", &attention->focal_length2, "pixels; 0: unknown");
  options.AddDefaultOption("layer", &attention->layer, "encoder layer, 0 first; -1: the last");
  options.AddDefaultOption("query_x", &attention->query_x, "pixel column in image 1; < 0: no query");
  options.AddDefaultOption("query_y", &attention->query_y, "pixel row in image 1");
  options.AddDefaultOption("panel_size", &attention->picture.panel_size, "pixels per image panel");
}

void AddMethodComparisonOptions(colmap::OptionManager& options, MethodComparisonOptions* comparison) {
  options.AddDefaultOption("weights", &comparison->weights, "default: the shipped weights");
  options.AddDefaultOption("network", &comparison->network, "0: comparison methods only");
  options.AddDefaultOption("baselines", &comparison->comparison_methods,
                           "comparison methods, comma-separated: sift, densecorrvol, identity, and the reference rows "
                           "true_pitch_zero_yaw, true_pitch_random_yaw, true_pitch_yaw_180");
  options.AddDefaultOption("densecorrvol_weights", &comparison->densecorrvol_weights,
                           "default: the shipped DenseCorrVol weights");
  options.AddDefaultOption("max_pairs", &comparison->max_pairs, "evenly spaced over the manifest; 0: all");
  options.AddDefaultOption("fov_deg", &comparison->crop_fov_deg, "field of view of the manifest's crops, degrees");
  options.AddDefaultOption("calibrate", &comparison->calibrate,
                           "fit the sigma calibration on these pairs (>= 100 validation pairs)");
  options.AddDefaultOption("calibrated_weights_path", &comparison->calibrated_weights_path,
                           "with --calibrate: a copy of the weights with the calibration in its sidecar");
  options.AddDefaultOption("num_threads", &comparison->num_threads, "LibTorch threads; -1: all");
  options.AddDefaultOption("precision", &comparison->precision, "the network's inference: fp32 or bf16");
}

void AddPanoramaPairOptions(colmap::OptionManager& options, PanoramaPairOptions* generation) {
  options.AddDefaultOption("split", &generation->split, "train, val, test or all");
  options.AddDefaultOption("num_large", &generation->num_large, "pairs with a relative rotation < 45 degrees");
  options.AddDefaultOption("num_small", &generation->num_small, "pairs with 45-90 degrees");
  options.AddDefaultOption("num_none", &generation->num_none, "pairs with > 90 degrees");
  options.AddDefaultOption("image_size", &generation->image_size, "crop side, pixels");
  options.AddDefaultOption("fov_deg", &generation->fov_deg, "crop field of view, degrees");
  options.AddDefaultOption("max_pitch_deg", &generation->max_pitch_deg, "-1: 30 for indoor kinds, else 45");
  options.AddDefaultOption("translation", &generation->translation, "pairs of two viewpoints of a scene (-T variant)");
  options.AddDefaultOption("seed", &generation->seed);
}

void AddTrainingRunOptions(colmap::OptionManager& options, TrainingRunOptions* training) {
  options.AddDefaultOption("architecture", &training->architecture, "cascaded_attention or densecorrvol (baseline)");
  options.AddDefaultOption("preset", &training->preset,
                           "paper or compact (cascaded_attention: with overrides, compact:model_dim=64)");
  options.AddDefaultOption("val_manifest", &training->val_manifest, "pairs.csv, or several separated by commas");
  options.AddDefaultOption("checkpoint_path", &training->checkpoint_path, "default: OUTPUT_PATH.checkpoints");
  options.AddDefaultOption("init_weights", &training->init_weights,
                           "start from these weights (e.g. a Large/Small stage)");
  options.AddDefaultOption("init_backbone_weights", &training->init_backbone_weights,
                           "start the backbone from these weights' (e.g. DenseCorrVol's) where names and shapes match");
  options.AddDefaultOption("overlap_classes", &training->overlap_classes, "all, or e.g. Large,Small");
  options.AddDefaultOption("steps", &training->training.steps);
  options.AddDefaultOption("batch_size", &training->training.batch_size);
  options.AddDefaultOption("learning_rate", &training->training.learning_rate);
  options.AddDefaultOption("final_lr_fraction", &training->training.final_lr_fraction,
                           "linear decay to lr * this; 1: constant");
  options.AddDefaultOption("warmup_steps", &training->training.warmup_steps, "linear warm-up from 0");
  options.AddDefaultOption("decay_start_fraction", &training->training.decay_start_fraction,
                           "flat learning rate until this fraction of the steps, then the decay");
  options.AddDefaultOption("checkpoint_every", &training->training.checkpoint_every, "steps");
  options.AddDefaultOption("validate_every", &training->training.validate_every, "steps");
  options.AddDefaultOption("log_every", &training->training.log_every, "steps");
  options.AddDefaultOption("max_val_pairs", &training->max_val_pairs);
  options.AddDefaultOption("swap_augmentation", &training->training.swap_augmentation);
  options.AddDefaultOption("appearance_augmentation", &training->training.appearance_augmentation,
                           "exposure, white balance, blur and noise per image");
  options.AddDefaultOption("precision", &training->training.precision, "fp32, or bf16 (autocast, fp32 weights)");
  options.AddDefaultOption("channels_last", &training->training.channels_last, "channels-last tensors");
  options.AddDefaultOption("seed", &training->seed);
  options.AddDefaultOption("num_threads", &training->num_threads, "LibTorch threads; -1: all");
}

}  // namespace colmapx
