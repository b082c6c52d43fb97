#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/prior_pair_selection.h"
#include "util/option_manager.h"

namespace colmapx {

int RunPriorPairSelector(int argc, char** argv) {
  std::string database_path, input_path, output_path;
  PriorPairSelectionOptions selection;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddRequiredOption("output_path", &output_path, "pair list: NAME1 NAME2 per line (matches_importer format)");
  AddPriorPairSelectionOptions(&options, &selection);
  options.Parse(argc, argv);
  try {
    const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);
    const std::vector<SparseModel> models = ReadModelsOfDatabase(input_path, names, database_path);
    const std::vector<PriorPairCandidate> pairs = SelectPriorPairs(database_path, models, selection);
    std::ostringstream out;
    out << "# Image pairs that need a rotation prior, best first (score = log(1 + inliers) + 2 / (1 + name "
           "distance))\n# NAME1 NAME2\n";
    for (const PriorPairCandidate& pair : pairs) {
      out << names.at(pair.image_id1) << " " << names.at(pair.image_id2) << "\n";
    }
    WriteFileAtomically(output_path, out.str());
    std::cout << "Selected " << pairs.size() << " pairs for rotation priors: " << output_path << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: prior_pair_selector: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
