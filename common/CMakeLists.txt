# common/ is the bottom of the dependency graph: the rotation conventions and small helpers, on Eigen and
# the standard library only.
add_library(colmapx_common
  atomic_file.cc
  comma_list.cc
  file_checks.cc
  file_digest.cc
  name_order.cc
  rotation_conventions.cc
  rotation_mean.cc
  text_file.cc)
target_include_directories(colmapx_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_common PUBLIC Eigen3::Eigen)
