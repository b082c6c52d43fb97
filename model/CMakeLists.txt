# model/ knows no COLMAP.
add_library(colmapx_model
  quaternion_loss.cc)
target_include_directories(colmapx_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_model PUBLIC colmapx_priors ${TORCH_LIBRARIES})
target_compile_options(colmapx_model PUBLIC ${TORCH_CXX_FLAGS})
