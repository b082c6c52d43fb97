# model/ knows no COLMAP.
add_library(colmapx_model
  attention_maps.cc
  cross_image_encoder.cc
  cube_map.cc
  dense_correlation_network.cc
  image_io.cc
  memory_reuse.cc
  network_input.cc
  pair_manifest.cc
  panorama_crops.cc
  panorama_pairs.cc
  parameter_transfer.cc
  positional_encoding.cc
  quaternion_loss.cc
  rotation_calibration.cc
  rotation_estimator.cc
  rotation_evaluation.cc
  resunet_backbone.cc
  rotation_network.cc
  rotation_network_config.cc
  rotation_training.cc
  rotation_weights.cc
  sift_rotation_baseline.cc)
target_include_directories(colmapx_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_model PUBLIC colmapx_priors ${TORCH_LIBRARIES} ${OpenCV_LIBS})
target_compile_options(colmapx_model PUBLIC ${TORCH_CXX_FLAGS})
