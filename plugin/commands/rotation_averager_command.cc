#include <filesystem>
#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"
#include "plugin/sfm/workspace_rotation_averaging.h"

namespace colmapx {

int RunRotationAverager(int argc, char** argv) {
  std::string database_path, input_path, output_path;
  ViewGraphOptions view_graph;
  RotationAveragingOptions averaging;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddRequiredOption("output_path", &output_path, "folder for rotations.txt and edges.csv");
  AddViewGraphOptions(options, &view_graph);
  AddRotationAveragingOptions(options, &averaging);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_averager", [&] {
    view_graph.Check();
    averaging.Check();
    PrintRotationAveragingSummary(
        AverageWorkspaceRotations(database_path, input_path, output_path, view_graph, averaging), std::cout);
    const std::filesystem::path output(output_path);
    std::cout << "Rotations: " << (output / "rotations.txt").string()
              << "\nPer-edge residuals: " << (output / "edges.csv").string() << std::endl;
  });
}

}  // namespace colmapx
