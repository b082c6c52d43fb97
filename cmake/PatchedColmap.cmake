# Builds COLMAP 3.8 from Debian's source package with colmap_patches/ applied (scripts/build_colmap.sh,
# cached per machine outside the build tree) and defines the interface target `colmap_patched`.
set(_colmap_patch_dir ${CMAKE_CURRENT_SOURCE_DIR}/colmap_patches)
file(GLOB _colmap_patches CONFIGURE_DEPENDS ${_colmap_patch_dir}/*)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_colmap_patches} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_colmap.sh)

message(STATUS "Building or finding the cached patched COLMAP (scripts/build_colmap.sh)")
execute_process(
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_colmap.sh
  OUTPUT_VARIABLE _colmap_output
  RESULT_VARIABLE _colmap_result)
if(NOT _colmap_result EQUAL 0)
  message(FATAL_ERROR "scripts/build_colmap.sh failed (exit ${_colmap_result}); see the messages above")
endif()
string(STRIP "${_colmap_output}" _colmap_output)
string(REGEX REPLACE ".*\n" "" COLMAP_PREFIX "${_colmap_output}")
message(STATUS "Patched COLMAP: ${COLMAP_PREFIX}")

# One BLAS for the whole process: the generic libblas.so.3, which scripts/install_deps.sh points at
# OpenBLAS. libceres-dev pulls in ATLAS; then Ceres' FindSuiteSparse finds it first and Debian's Ceres target
# names it too, and ATLAS's Fortran BLAS (libf77blas), linked into an executable ahead of libblas.so.3,
# answers every sgemm_, LibTorch's included: single-threaded, and training 1.7x slower (docs/training.md,
# "Throughput"). Nothing here uses ATLAS's own symbols.
set(BLA_VENDOR Generic)

# The prefix changes with the patch series: never reuse a COLMAP_DIR cached by an earlier configure.
unset(COLMAP_DIR CACHE)
find_package(COLMAP REQUIRED CONFIG PATHS ${COLMAP_PREFIX}/share/colmap NO_DEFAULT_PATH)
find_package(OpenMP REQUIRED)
get_target_property(_ceres_link_libraries Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_link_libraries EXCLUDE REGEX "/lib(f77blas|atlas)\\.so$")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_ceres_link_libraries}")

# An imported static library, so that CMake knows what libcolmap.a needs and orders the link line by it
# (Ceres, for one, must come after it even when another target linked Ceres first).
set(_colmap_lib_dir ${COLMAP_PREFIX}/lib/colmap)
set(_colmap_internal_libraries)
foreach(_lib ${COLMAP_INTERNAL_LIBRARIES})
  if(EXISTS ${_colmap_lib_dir}/lib${_lib}.a)
    list(APPEND _colmap_internal_libraries ${_colmap_lib_dir}/lib${_lib}.a)
  else()
    list(APPEND _colmap_internal_libraries ${_lib})  # a system library, e.g. sqlite3
  endif()
endforeach()
add_library(colmap_patched STATIC IMPORTED GLOBAL)
set_target_properties(colmap_patched PROPERTIES IMPORTED_LOCATION ${_colmap_lib_dir}/libcolmap.a)
target_include_directories(colmap_patched SYSTEM INTERFACE ${COLMAP_INCLUDE_DIRS})
target_link_libraries(colmap_patched INTERFACE ${_colmap_internal_libraries} ${COLMAP_EXTERNAL_LIBRARIES}
                      OpenMP::OpenMP_CXX)
target_compile_definitions(colmap_patched INTERFACE OPENMP_ENABLED)
