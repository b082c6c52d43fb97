// The command-line options of the options structs of the commands that run a network (LibTorch), as
// option_registration.h does for the others.
#pragma once

// COLMAP's std::vector specializations for fixed-size Eigen types must come before any header that uses
// such a vector (model/method_comparison.h does).
#include "plugin/commands/option_registration.h"

#include "model/attention_map_rendering.h"
#include "model/image_pair_rotation.h"
#include "model/method_comparison.h"
#include "model/panorama_pair_generation.h"
#include "model/training_run.h"
#include "plugin/pipeline/bridged_reconstruction.h"
#include "plugin/sfm/rotation_prior_estimation.h"

namespace colmapx {

// --weights, --PriorEstimation.batch_size, num_threads and overwrite.
void AddRotationPriorEstimationOptions(colmap::OptionManager& options, RotationPriorEstimationOptions* estimation);
// --PriorEstimation.num_shards, shard_index and output_path: rotation_prior_estimator only.
void AddPriorShardingOptions(colmap::OptionManager& options, RotationPriorEstimationOptions* estimation);
// Every section of bridged_reconstructor: COLMAP's stages' (ImageReader, SiftExtraction, SiftMatching,
// ExhaustiveMatching, Mapper, BundleAdjustment; GPU SIFT off and one camera by default) and ours.
void AddBridgedReconstructionOptions(colmap::OptionManager& options, BridgedReconstructionOptions* reconstruction);

void AddImagePairRotationOptions(colmap::OptionManager& options, ImagePairRotationOptions* estimation);
void AddAttentionMapOptions(colmap::OptionManager& options, AttentionMapOptions* attention);
void AddMethodComparisonOptions(colmap::OptionManager& options, MethodComparisonOptions* comparison);
void AddPanoramaPairOptions(colmap::OptionManager& options, PanoramaPairOptions* generation);
void AddTrainingRunOptions(colmap::OptionManager& options, TrainingRunOptions* training);

}  // namespace colmapx
