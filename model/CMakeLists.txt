# model/: the rotation networks (LibTorch), their data, training and evaluation. Knows no COLMAP.
add_library(colmapx_model
  attention_correspondence.cc
  attention_map_rendering.cc
  attention_maps.cc
  cross_image_encoder.cc
  cpu_kernels.cc
  cube_map.cc
  dense_correlation_config.cc
  dense_correlation_network.cc
  fast_dropout.cc
  image_io.cc
  image_pair_rotation.cc
  crop_manhattan_frame.cc
  memory_reuse.cc
  method_comparison.cc
  mixed_precision.cc
  multihead_attention.cc
  network_input.cc
  pair_augmentation.cc
  pair_manifest.cc
  panorama_crops.cc
  panorama_list.cc
  panorama_pair_generation.cc
  panorama_pairs.cc
  parameter_transfer.cc
  positional_encoding.cc
  prediction_table.cc
  quaternion_loss.cc
  quaternion_rows.cc
  resunet_backbone.cc
  rotation_calibration.cc
  rotation_estimator.cc
  rotation_evaluation.cc
  rotation_network.cc
  rotation_network_config.cc
  rotation_training.cc
  rotation_weights.cc
  weights_averaging.cc
  weights_sidecar.cc
  shipped_weights.cc
  sift_rotation_baseline.cc
  training_run.cc
  transformer_layers.cc
  yaw_pitch_bins.cc)
target_include_directories(colmapx_model PUBLIC ${PROJECT_SOURCE_DIR})
# Absolute paths only on the one file that reads them: a clone at another path then misses ccache on that
# file alone, not on every file of the target.
set_source_files_properties(shipped_weights.cc PROPERTIES
  COMPILE_DEFINITIONS COLMAPX_WEIGHTS_FOLDER="${PROJECT_SOURCE_DIR}/model/weights")
target_link_libraries(colmapx_model PUBLIC colmapx_common colmapx_priors ${TORCH_LIBRARIES} ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_compile_options(colmapx_model PUBLIC ${TORCH_CXX_FLAGS})
