# model/ knows no COLMAP.
add_library(colmapx_model
  cross_image_encoder.cc
  positional_encoding.cc
  quaternion_loss.cc
  resunet_backbone.cc
  rotation_network.cc
  rotation_network_config.cc)
target_include_directories(colmapx_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_model PUBLIC colmapx_priors ${TORCH_LIBRARIES})
target_compile_options(colmapx_model PUBLIC ${TORCH_CXX_FLAGS})
