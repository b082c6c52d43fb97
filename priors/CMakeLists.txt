# priors/ knows no LibTorch and no COLMAP.
add_library(colmapx_priors
  connected_components.cc
  rotation_conventions.cc)
target_include_directories(colmapx_priors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_priors PUBLIC Eigen3::Eigen)
