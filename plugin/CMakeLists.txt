# plugin/ ties model/ and priors/ to COLMAP.
add_library(colmapx_plugin
  atomic_file.cc
  attention_map_renderer_command.cc
  bridged_reconstructor_command.cc
  commands.cc
  default_weights.cc
  known_rotation_baseline.cc
  model_bridger_command.cc
  model_bridging.cc
  panorama_pair_generator_command.cc
  prior_pair_selection.cc
  prior_pair_selector_command.cc
  rotation_averager_command.cc
  rotation_estimator_command.cc
  rotation_model_evaluator_command.cc
  rotation_model_trainer_command.cc
  rotation_prior_estimator_command.cc
  rotation_prior_io_commands.cc
  sparse_models.cc
  view_graph.cc
  view_graph_analysis.cc
  view_graph_analyzer_command.cc
  view_graph_drawing.cc
  weak_match_bridging.cc)
target_include_directories(colmapx_plugin PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(colmapx_plugin PRIVATE
  COLMAPX_WEIGHTS_FOLDER="${PROJECT_SOURCE_DIR}/model/weights")
target_link_libraries(colmapx_plugin PUBLIC colmapx_model colmapx_priors colmap_patched
                      nlohmann_json::nlohmann_json ${OpenCV_LIBS})

add_executable(colmap-extended main.cc)
target_link_libraries(colmap-extended PRIVATE colmapx_plugin)
install(TARGETS colmap-extended DESTINATION bin)
