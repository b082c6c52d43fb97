# plugin/ ties model/ and priors/ to COLMAP: sfm/ (view graph, analysis, pair selection, prior estimation
# into the database, bridging), pipeline/ (bridged_reconstructor's stages), commands/ (one thin file per
# command: options, one call, printing). colmapx_plugin has no LibTorch; colmapx_plugin_networks adds what
# runs a network. colmap-extended links the first and runs the network commands through
# colmap-extended-networks, which links both: LibTorch's loading (about 0.6 s) is paid only where it is used.
add_library(colmapx_plugin
  commands/bundle_adjuster_command.cc
  commands/command_registry.cc
  commands/command_support.cc
  commands/model_bridger_command.cc
  commands/option_registration.cc
  commands/prior_pair_selector_command.cc
  commands/rotation_averager_command.cc
  commands/rotation_prior_io_commands.cc
  commands/view_graph_analyzer_command.cc
  sfm/bridge_candidate_drawing.cc
  sfm/bridge_decisions.cc
  sfm/bridge_placement_state.cc
  sfm/bridge_placement_strategies.cc
  sfm/bridged_model_refinement.cc
  sfm/camera_layout_drawing.cc
  sfm/colmap_database.cc
  sfm/image_manhattan_frames.cc
  sfm/model_bridging.cc
  sfm/prior_bundle_adjustment.cc
  sfm/prior_pair_selection.cc
  sfm/rotation_prior_io.cc
  sfm/sparse_model_files.cc
  sfm/sparse_models.cc
  sfm/stored_rotation_priors.cc
  sfm/verified_pairs.cc
  sfm/view_graph.cc
  sfm/view_graph_analysis.cc
  sfm/view_graph_drawing.cc
  sfm/weak_match_bridging.cc
  sfm/workspace_rotation_averaging.cc)
target_include_directories(colmapx_plugin PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(colmapx_plugin PUBLIC colmapx_priors colmap_patched nlohmann_json::nlohmann_json ${OpenCV_LIBS})

add_library(colmapx_plugin_networks
  commands/attention_map_renderer_command.cc
  commands/bridge_vote_calibrator_command.cc
  commands/bridged_reconstructor_command.cc
  commands/panorama_pair_generator_command.cc
  commands/rotation_estimator_command.cc
  commands/rotation_model_averager_command.cc
  commands/rotation_model_evaluator_command.cc
  commands/rotation_model_trainer_command.cc
  commands/rotation_prior_estimator_command.cc
  commands/network_command_registry.cc
  commands/network_option_registration.cc
  pipeline/bridged_reconstruction.cc
  pipeline/bridged_reconstruction_summary.cc
  pipeline/stock_stages.cc
  sfm/bridge_vote_calibration.cc
  sfm/rotation_prior_estimation.cc)
target_link_libraries(colmapx_plugin_networks PUBLIC colmapx_plugin colmapx_model)

add_executable(colmap-extended-networks networks_main.cc)
target_link_libraries(colmap-extended-networks PRIVATE colmapx_plugin_networks)
add_executable(colmap-extended main.cc)
target_link_libraries(colmap-extended PRIVATE colmapx_plugin)
# Building colmap-extended builds what it forwards to.
add_dependencies(colmap-extended colmap-extended-networks)
install(TARGETS colmap-extended colmap-extended-networks DESTINATION bin)
