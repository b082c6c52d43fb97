cmake_minimum_required(VERSION 3.18)
project(colmap_extended VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths hashed relative to the source tree, so that a fresh clone in another folder (CI) reuses the cache.
  set(CCACHE_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_LAUNCHER})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_LAUNCHER})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PatchedColmap)  # builds (once per machine) and imports COLMAP 3.8 + colmap_patches/

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(nlohmann_json REQUIRED)

add_compile_options(-Wall -Wextra)
add_subdirectory(common)
add_subdirectory(priors)
add_subdirectory(model)
add_subdirectory(plugin)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
