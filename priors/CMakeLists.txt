# priors/: rotation priors and the geometry on them (averaging, exchange formats, known-rotation
# translation). Knows no LibTorch and no COLMAP.
find_package(Ceres REQUIRED)
add_library(colmapx_priors
  bridge_rotation_consensus.cc
  bridge_vote_reliability.cc
  connected_components.cc
  image_pair_list.cc
  known_rotation_translation.cc
  manhattan_bridge_candidates.cc
  manhattan_frame.cc
  prior_formats.cc
  prior_shards.cc
  prior_validation.cc
  rotation_averaging.cc
  rotation_spanning_tree.cc)
target_include_directories(colmapx_priors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_priors PUBLIC colmapx_common Ceres::ceres nlohmann_json::nlohmann_json)
