#include "plugin/commands/network_option_registration.h"

#include "base/image_reader.h"
#include "feature/sift.h"

namespace colmapx {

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
  options.AddDefaultOption("manhattan_snap_max_sigmas", &estimation->manhattan_snap_max_sigmas,
                           "> 0: move the estimate onto the two images' Manhattan frames when within this many of "
                           "its sigmas (and 45 deg); 0: the network's estimate");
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
  options.AddDefaultOption("manhattan_snap_max_sigmas", &comparison->manhattan_snap_max_sigmas,
                           "> 0: a second network row, each estimate moved onto the crops' Manhattan frames when "
                           "within this many of its sigmas (and 45 deg); 0: none");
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
  options.AddDefaultOption("none_share", &training->none_share,
                           "leave None pairs out until they are this share of the training pairs; -1: all");
  options.AddDefaultOption("none_pairs_train_matching", &training->none_pairs_train_matching,
                           "cascaded_attention, 0: None pairs train only what follows Decoder-0");
  options.AddDefaultOption("bin_label_sigma_deg", &training->bin_label_sigma_deg,
                           "bins heads: circular Gaussian targets of this width, degrees; 0: one-hot bins");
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
  options.AddDefaultOption("mirror_augmentation", &training->training.mirror_augmentation,
                           "both crops mirrored left-right, ground truth with them");
  options.AddDefaultOption("appearance_augmentation", &training->training.appearance_augmentation,
                           "exposure, white balance, blur and noise per image");
  options.AddDefaultOption("precision", &training->training.precision, "fp32, or bf16 (autocast, fp32 weights)");
  options.AddDefaultOption("channels_last", &training->training.channels_last, "channels-last tensors");
  options.AddDefaultOption("seed", &training->seed);
  options.AddDefaultOption("num_threads", &training->num_threads, "LibTorch threads; -1: all");
}

}  // namespace colmapx
