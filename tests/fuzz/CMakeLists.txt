# libFuzzer targets for the parsers of user files, built with clang apart from the main build:
#   scripts/fuzz.sh SECONDS     (configures build-fuzz/ with clang++, runs every target)
# Each target compiles the parser's own sources with -fsanitize=fuzzer,address,undefined.
cmake_minimum_required(VERSION 3.18)
project(colmapx_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

function(add_fuzz_target name source)
  add_executable(${name} ${source} ${ARGN})
  target_include_directories(${name} PRIVATE ${root})
  target_compile_options(${name} PRIVATE -g -O1 ${sanitizers})
  target_link_options(${name} PRIVATE ${sanitizers})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS})
endfunction()

set(prior_sources ${root}/priors/prior_formats.cc ${root}/priors/prior_validation.cc
                  ${root}/common/rotation_conventions.cc)
foreach(format glomap 1dsfm g2o json)
  add_fuzz_target(fuzz_prior_${format} fuzz_prior_files.cc ${prior_sources})
  target_compile_definitions(fuzz_prior_${format} PRIVATE COLMAPX_FUZZ_FORMAT="${format}")
endforeach()
add_fuzz_target(fuzz_image_pair_list fuzz_image_pair_list.cc ${root}/priors/image_pair_list.cc)
add_fuzz_target(fuzz_pair_manifest fuzz_pair_manifest.cc ${root}/model/pair_manifest.cc
                ${root}/model/panorama_crops.cc ${root}/common/rotation_conventions.cc)
add_fuzz_target(fuzz_panorama_csv fuzz_panorama_csv.cc ${root}/model/panorama_list.cc ${root}/model/panorama_pairs.cc
                ${root}/model/panorama_crops.cc ${root}/common/rotation_conventions.cc)
add_fuzz_target(fuzz_weights_sidecar fuzz_weights_sidecar.cc ${root}/model/weights_sidecar.cc
                ${root}/model/dense_correlation_config.cc ${root}/model/rotation_network_config.cc
                ${root}/model/rotation_calibration.cc ${root}/common/atomic_file.cc)

# The seed corpus, from the project's own writers (a plain program: no fuzzer main).
add_executable(fuzz_seed_writer fuzz_seed_writer.cc ${prior_sources} ${root}/model/pair_manifest.cc
               ${root}/model/panorama_crops.cc)
target_include_directories(fuzz_seed_writer PRIVATE ${root})
target_link_libraries(fuzz_seed_writer PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS})
