# priors/ knows no LibTorch and no COLMAP.
find_package(Ceres REQUIRED)
add_library(colmapx_priors
  connected_components.cc
  prior_formats.cc
  rotation_averaging.cc
  rotation_conventions.cc
  rotation_spanning_tree.cc)
target_include_directories(colmapx_priors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_priors PUBLIC Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json)
