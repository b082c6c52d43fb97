#include <iostream>
#include <stdexcept>

#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/view_graph_analysis.h"
#include "util/option_manager.h"

namespace colmapx {

int RunViewGraphAnalyzer(int argc, char** argv) {
  std::string database_path;
  std::string input_path;
  std::string output_path;
  int min_num_inliers = 15;  // Mapper.min_num_matches: pairs below it never link images in the mapper

  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddDefaultOption("output_path", &output_path, "JSON report; optional");
  options.AddDefaultOption("min_num_inliers", &min_num_inliers);
  options.Parse(argc, argv);

  try {
    const ViewGraphReport report = AnalyzeViewGraph(database_path, input_path, min_num_inliers);
    PrintReport(report, std::cout);
    if (!output_path.empty()) {
      WriteFileAtomically(output_path, ReportToJson(report).dump(2) + "\n");
      std::cout << "\nJSON report: " << output_path << std::endl;
    }
  } catch (const std::exception& error) {
    std::cerr << "ERROR: view_graph_analyzer: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
