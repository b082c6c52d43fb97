#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"

namespace colmapx {

int RunViewGraphAnalyzer(int argc, char** argv) {
  std::string database_path, input_path, output_path;
  ViewGraphAnalysisOptions analysis;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddDefaultOption("output_path", &output_path, "JSON report; optional");
  AddViewGraphAnalysisOptions(options, &analysis);
  options.Parse(argc, argv);
  return RunCommandBody("view_graph_analyzer", [&] {
    analysis.Check();
    PrintReport(AnalyzeViewGraph(database_path, input_path, output_path, analysis), std::cout);
    if (!output_path.empty()) std::cout << "\nJSON report: " << output_path << std::endl;
  });
}

}  // namespace colmapx
