find_package(GTest REQUIRED)
include(GoogleTest)

find_program(DEBIAN_COLMAP colmap PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's, with the numpy and PIL the project installs (another python3 on PATH may lack them).
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(COLMAPX_SCENES ${CMAKE_BINARY_DIR}/scenes)

add_library(colmapx_test_support STATIC support/ground_truth_priors.cc support/synthetic_crops.cc
            support/synthetic_line_segments.cc support/synthetic_view_graph.cc support/synthetic_workspace.cc
            support/test_support.cc)
target_link_libraries(colmapx_test_support PUBLIC colmapx_plugin_networks GTest::gtest)
# The absolute paths go to test_support.cc alone (the only reader), so that a clone at another path misses
# ccache on that one file rather than on every test.
set(test_support_paths
  COLMAPX_BINARY="$<TARGET_FILE:colmap-extended>"
  COLMAPX_DEBIAN_COLMAP="${DEBIAN_COLMAP}"
  COLMAPX_TEST_SCRATCH="${CMAKE_BINARY_DIR}/test_scratch"
  COLMAPX_SCENES="${COLMAPX_SCENES}")
set_source_files_properties(support/test_support.cc PROPERTIES COMPILE_DEFINITIONS "${test_support_paths}")

# Unit and component tests: seconds each, no rendered scenes. One file per module, mirroring the source tree.
add_executable(fast_tests
  bad_input/bad_input_test.cc
  common/atomic_file_test.cc
  common/name_order_test.cc
  common/parallel_for_test.cc
  common/rotation_conventions_test.cc
  common/rotation_mean_test.cc
  model/attention_correspondence_test.cc
  model/attention_map_test.cc
  model/cpu_kernels_test.cc
  model/crop_manhattan_frame_test.cc
  model/cube_map_test.cc
  model/dense_correlation_network_test.cc
  model/fast_dropout_test.cc
  model/image_io_test.cc
  model/image_pair_rotation_test.cc
  model/memory_reuse_test.cc
  model/method_comparison_test.cc
  model/multihead_attention_test.cc
  model/network_input_test.cc
  model/pair_augmentation_test.cc
  model/pair_manifest_test.cc
  model/panorama_crops_test.cc
  model/panorama_list_test.cc
  model/panorama_pair_generation_test.cc
  model/panorama_pairs_test.cc
  model/quaternion_loss_test.cc
  model/quaternion_rows_test.cc
  model/rotation_calibration_test.cc
  model/rotation_estimator_test.cc
  model/rotation_evaluation_test.cc
  model/rotation_network_test.cc
  model/rotation_training_test.cc
  model/rotation_weights_test.cc
  model/sift_rotation_baseline_test.cc
  model/sigma_calibration_command_test.cc
  model/training_run_test.cc
  model/weights_averaging_test.cc
  model/yaw_pitch_bins_test.cc
  plugin/bridge_vote_calibrator_test.cc
  plugin/command_line_test.cc
  plugin/linked_libraries_test.cc
  plugin/option_checks_test.cc
  plugin/output_paths_test.cc
  plugin/prior_pair_selector_test.cc
  plugin/rotation_prior_io_test.cc
  plugin/rotation_priors_database_test.cc
  plugin/sparse_models_test.cc
  plugin/synthetic_workspace_test.cc
  plugin/view_graph_analyzer_test.cc
  plugin/view_graph_test.cc
  plugin/weak_match_bridging_test.cc
  priors/bridge_rotation_consensus_test.cc
  priors/bridge_vote_reliability_test.cc
  priors/connected_components_test.cc
  priors/known_rotation_translation_test.cc
  priors/manhattan_bridge_candidates_test.cc
  priors/manhattan_frame_test.cc
  priors/prior_formats_test.cc
  priors/prior_shards_test.cc
  priors/rotation_averaging_test.cc)
target_link_libraries(fast_tests PRIVATE colmapx_test_support GTest::gtest_main)
add_dependencies(fast_tests colmap-extended)
# Added at configure time (not discovered) so that the list-valued LABELS survive.
gtest_add_tests(TARGET fast_tests TEST_LIST fast_test_names)
# One thread per test process: CTest runs tests in parallel, and LibTorch's OpenMP threads oversubscribed
# across processes run 10x slower, not 2x.
set_tests_properties(${fast_test_names} PROPERTIES LABELS "fast;full" ENVIRONMENT OMP_NUM_THREADS=1)

# Rendered scenes (POV-Ray, cached per machine by content hash) as CTest fixtures.
foreach(scene room_turn tripod room_turn_90 room_uturn room_turn_with_frames)
  add_test(NAME render_${scene}
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/scenes/render_scene.py ${scene}
                   ${COLMAPX_SCENES}/${scene})
  set_tests_properties(render_${scene} PROPERTIES FIXTURES_SETUP rendered_scenes LABELS full TIMEOUT 1200)
endforeach()

add_executable(scene_tests scenes/manhattan_frame_scene_test.cc scenes/scene_ground_truth_test.cc)
target_link_libraries(scene_tests PRIVATE colmapx_test_support GTest::gtest_main)
gtest_discover_tests(scene_tests PROPERTIES LABELS full FIXTURES_REQUIRED rendered_scenes DISCOVERY_TIMEOUT 60)

# Stock reconstruction of room_turn; its workspace is the fixture of the tests that need a real database.
add_executable(room_turn_reconstruction_tests scenes/room_turn_reconstruction_test.cc)
target_link_libraries(room_turn_reconstruction_tests PRIVATE colmapx_test_support GTest::gtest_main)
add_dependencies(room_turn_reconstruction_tests colmap-extended)
gtest_discover_tests(room_turn_reconstruction_tests PROPERTIES LABELS full FIXTURES_REQUIRED rendered_scenes
                     FIXTURES_SETUP room_turn_workspace TIMEOUT 1800 DISCOVERY_TIMEOUT 60)

add_executable(tripod_tests scenes/tripod_rotation_averaging_test.cc)
target_link_libraries(tripod_tests PRIVATE colmapx_test_support GTest::gtest_main)
add_dependencies(tripod_tests colmap-extended)
gtest_discover_tests(tripod_tests PROPERTIES LABELS full FIXTURES_REQUIRED rendered_scenes TIMEOUT 1800
                     DISCOVERY_TIMEOUT 60)

add_executable(room_turn_workspace_tests
  scenes/bundle_adjuster_priors_test.cc
  scenes/kill_test.cc
  scenes/model_bridger_scene_test.cc
  scenes/rotation_averager_scene_test.cc
  scenes/rotation_prior_estimator_scene_test.cc)
target_link_libraries(room_turn_workspace_tests PRIVATE colmapx_test_support GTest::gtest_main)
add_dependencies(room_turn_workspace_tests colmap-extended)
gtest_discover_tests(room_turn_workspace_tests PROPERTIES LABELS full FIXTURES_REQUIRED room_turn_workspace
                     TIMEOUT 600 DISCOVERY_TIMEOUT 60 ENVIRONMENT OMP_NUM_THREADS=1)

# The end-to-end command with the shipped weights on both scenes.
# Prior estimation sharded over a one-node Slurm cluster started by the test (skipped, exit 77, only when
# the daemons cannot start on the machine).
add_test(NAME slurm_sharded_prior_estimation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/sharded_prior_estimation_test.sh $<TARGET_FILE:colmap-extended>
                 ${CMAKE_BINARY_DIR}/test_scratch/room_turn_workspace ${COLMAPX_SCENES}/room_turn/images
                 ${PROJECT_SOURCE_DIR}/model/weights/compact.pt ${CMAKE_BINARY_DIR}/test_scratch/slurm_sharded)
set_tests_properties(slurm_sharded_prior_estimation PROPERTIES LABELS full FIXTURES_REQUIRED room_turn_workspace
                     SKIP_RETURN_CODE 77 TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)

add_executable(bridged_reconstructor_tests scenes/bridged_reconstructor_test.cc)
target_link_libraries(bridged_reconstructor_tests PRIVATE colmapx_test_support GTest::gtest_main)
add_dependencies(bridged_reconstructor_tests colmap-extended)
gtest_discover_tests(bridged_reconstructor_tests PROPERTIES LABELS full FIXTURES_REQUIRED rendered_scenes
                     TIMEOUT 1800 DISCOVERY_TIMEOUT 60 ENVIRONMENT OMP_NUM_THREADS=1)

add_executable(model_training_tests model/rotation_overfit_test.cc)
target_link_libraries(model_training_tests PRIVATE colmapx_test_support GTest::gtest_main)
gtest_discover_tests(model_training_tests PROPERTIES LABELS full TIMEOUT 900 DISCOVERY_TIMEOUT 60
                     ENVIRONMENT OMP_NUM_THREADS=1)

add_test(NAME patch_series COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/patch_series_test.sh
                                   ${CMAKE_BINARY_DIR}/test_scratch/patch_series)
set_tests_properties(patch_series PROPERTIES LABELS "fast;full")

# Benchmarks print tables; they are run by scripts/bench_*.sh, not by CTest.
add_executable(bench_rotation_averaging bench/bench_rotation_averaging.cc)
target_link_libraries(bench_rotation_averaging PRIVATE colmapx_test_support)

add_executable(bench_workspace_stages bench/bench_workspace_stages.cc)
target_link_libraries(bench_workspace_stages PRIVATE colmapx_test_support)
add_dependencies(bench_workspace_stages colmap-extended)

add_executable(bench_rotation_network bench/bench_rotation_network.cc)
target_link_libraries(bench_rotation_network PRIVATE colmapx_model)
add_executable(bench_training_precision bench/bench_training_precision.cc)
target_link_libraries(bench_training_precision PRIVATE colmapx_model)
add_executable(bench_dropout bench/bench_dropout.cc)
target_link_libraries(bench_dropout PRIVATE colmapx_model)
add_executable(bench_python_comparison bench/bench_python_comparison.cc)
target_link_libraries(bench_python_comparison PRIVATE colmapx_model)

# Probes write what a network computes for a script to analyse (scripts/none_yaw_probe.sh); the test ties
# the dump to the estimator.
add_executable(pair_feature_dump probes/pair_feature_dump.cc)
target_link_libraries(pair_feature_dump PRIVATE colmapx_model)
add_test(NAME pair_feature_dump_agrees_with_the_estimator
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/probes/pair_feature_dump_test.py
                 $<TARGET_FILE:pair_feature_dump> $<TARGET_FILE:colmap-extended>
                 ${PROJECT_SOURCE_DIR}/model/weights/compact.pt ${CMAKE_BINARY_DIR}/test_scratch/pair_feature_dump)
set_tests_properties(pair_feature_dump_agrees_with_the_estimator PROPERTIES LABELS "fast;full"
                     ENVIRONMENT OMP_NUM_THREADS=1)
