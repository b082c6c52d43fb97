#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "util/option_manager.h"

#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/number_format.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_command_registry.h"
#include "plugin/sfm/bridge_vote_calibration.h"

namespace colmapx {

int RunBridgeVoteCalibrator(int argc, char** argv) {
  std::string manifest_path, predictions_path, output_path;
  BridgeVoteCalibrationOptions calibration;
  colmap::OptionManager options;
  options.AddRequiredOption("manifest", &manifest_path, "pairs.csv of panorama_pair_generator (validation pairs)");
  options.AddRequiredOption("predictions", &predictions_path,
                            "predictions.csv of rotation_model_evaluator on that manifest (one network)");
  options.AddDefaultOption("output_path", &output_path, "Markdown file for the tables (default: print only)");
  options.AddDefaultOption("classes", &calibration.classes, "overlap classes of the pairs that vote: Large,Small,None");
  options.AddDefaultOption("max_pairs", &calibration.max_pairs, "the largest simulated bridge, in pairs");
  options.AddDefaultOption("candidate_sigma_deg", &calibration.candidate_sigma_deg,
                           "sigma of the candidates (the two parts' Manhattan frames)");
  options.AddDefaultOption("crop_fov_deg", &calibration.crop_fov_deg, "the crops' horizontal field of view");
  options.AddDefaultOption("weights_to_try", &calibration.weights_to_try,
                           "weights of network priors that claim no overlap, comma-separated");
  options.AddDefaultOption("require_safe_default", &calibration.require_safe_default,
                           "fail when a decisive vote is wrong at the bridger's default weight");
  options.AddDefaultOption("Bridging.min_candidate_probability", &calibration.vote.min_probability);
  options.AddDefaultOption("Bridging.candidate_outlier_probability", &calibration.vote.outlier_probability);
  options.AddDefaultOption("Bridging.small_overlap_prior_weight", &calibration.vote.small_overlap_prior_weight);
  options.Parse(argc, argv);
  return RunCommandBody("bridge_vote_calibrator", [&] {
    if (!output_path.empty()) {
      RequireOutputApartFromInputs(output_path, {manifest_path, predictions_path});
      const std::filesystem::path folder = std::filesystem::absolute(output_path).parent_path();
      if (!std::filesystem::is_directory(folder))
        throw std::runtime_error(output_path + ": no such folder " + folder.string());
    }
    const BridgeVoteCalibration result = CalibrateBridgeVote(manifest_path, predictions_path, calibration);
    if (!output_path.empty()) WriteFileAtomically(output_path, result.markdown);
    std::cout << result.markdown << std::flush;
    const VoteReliability& at_default = result.reliabilities[result.default_index];
    if (calibration.require_safe_default && at_default.num_decisive_wrong > 0) {
      throw std::runtime_error(
          predictions_path + ": " + std::to_string(at_default.num_decisive_wrong) + " of " +
          std::to_string(at_default.num_decisive) + " decisive votes wrong at the bridger's weight " +
          FixedDecimals(at_default.no_overlap_prior_weight, 2) + ": these priors would merge scenes wrong");
    }
  });
}

}  // namespace colmapx
