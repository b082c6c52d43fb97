#include "plugin/pipeline/bridged_reconstruction.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <unordered_map>

#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.h"
#include "plugin/pipeline/bridged_reconstruction_summary.h"
#include "plugin/pipeline/stock_stages.h"
#include "plugin/sfm/bridge_candidate_drawing.h"
#include "plugin/sfm/bridged_model_refinement.h"
#include "plugin/sfm/camera_layout_drawing.h"
#include "plugin/sfm/sparse_model_files.h"
#include "plugin/sfm/view_graph_drawing.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct WorkspacePaths {
  std::string database, stock, bridged;
  fs::path root;
};

// Runs one stage, timing it; `run` returns the stage's exit code (a throw is a failure of the whole job).
void RunStage(const std::string& name, bool stock, const std::function<int()>& run, std::vector<StageTiming>* stages) {
  std::cout << "[bridged_reconstructor] stage " << name << std::endl;
  const auto start = std::chrono::steady_clock::now();
  const int exit_code = run();
  stages->push_back(
      {name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), exit_code, stock});
}

WorkspacePaths PrepareWorkspace(const std::string& image_path, const std::string& workspace_path) {
  const fs::path root(workspace_path);
  if (!fs::is_directory(image_path)) throw std::runtime_error(image_path + ": no such image folder");
  // COLMAP's image reader reads every file below the folder and aborts when there is none.
  size_t num_files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(image_path)) num_files += entry.is_regular_file();
  if (num_files < 2) {
    throw std::runtime_error(image_path + ": holds " + std::to_string(num_files) +
                             " files; a reconstruction needs at least two images");
  }
  if (fs::exists(root / "database.db")) {
    throw std::runtime_error((root / "database.db").string() + ": exists; give a new workspace folder");
  }
  fs::create_directories(root / "sparse" / "stock");
  return {(root / "database.db").string(), (root / "sparse" / "stock").string(), (root / "sparse" / "bridged").string(),
          root};
}

// Feature extraction, exhaustive matching and mapping as stock COLMAP runs them.
// COLMAP's option structs of the stock stages, with the shorthands applied.
struct StockStageOptions {
  colmap::ImageReaderOptions reader;
  colmap::SiftExtractionOptions extraction;
  colmap::SiftMatchingOptions matching;
  colmap::ExhaustiveMatchingOptions exhaustive;
  colmap::IncrementalMapperOptions mapper;
};

StockStageOptions ResolveStockStageOptions(const std::string& image_path, const WorkspacePaths& paths,
                                           const colmap::OptionManager& stock_options,
                                           const BridgedReconstructionOptions& options) {
  StockStageOptions stock{*stock_options.image_reader, *stock_options.sift_extraction, *stock_options.sift_matching,
                          *stock_options.exhaustive_matching, *stock_options.mapper};
  stock.reader.database_path = paths.database;
  stock.reader.image_path = image_path;
  if (!options.camera_model.empty()) stock.reader.camera_model = options.camera_model;
  if (!options.camera_params.empty()) stock.reader.camera_params = options.camera_params;
  if (options.num_threads != 0) {
    stock.extraction.num_threads = stock.matching.num_threads = stock.mapper.num_threads = options.num_threads;
  }
  return stock;
}

// Feature extraction, exhaustive matching and mapping as stock COLMAP runs them.
void RunStockStages(const std::string& image_path, const WorkspacePaths& paths, const StockStageOptions& stock,
                    std::vector<StageTiming>* stages) {
  RunStage(
      "feature_extractor", true,
      [&] {
        ExtractFeatures(stock.reader, stock.extraction);
        return EXIT_SUCCESS;
      },
      stages);
  RunStage(
      "exhaustive_matcher", true,
      [&] {
        MatchExhaustively(paths.database, stock.exhaustive, stock.matching);
        return EXIT_SUCCESS;
      },
      stages);
  // A mapper without a model (e.g. a pure rotation) is what we are here for: go on.
  RunStage(
      "mapper", true,
      [&] {
        return MapIncrementally(paths.database, image_path, paths.stock, stock.mapper) > 0 ? EXIT_SUCCESS
                                                                                           : EXIT_FAILURE;
      },
      stages);
}

std::vector<std::string> DrawViewGraphs(const WorkspacePaths& paths, const BridgingResult& bridging,
                                        const std::map<ImageId, int>& stock_model_of_image) {
  std::map<ImageId, int> bridged_model_of_image;
  for (const colmap::image_t id : bridging.reconstruction.RegImageIds()) bridged_model_of_image[id] = 0;
  const std::string before = (paths.root / "view_graph_before.png").string();
  const std::string after = (paths.root / "view_graph_after.png").string();
  cv::imwrite(before, DrawViewGraph(bridging.graph, stock_model_of_image, "before: stock COLMAP mapper", false));
  cv::imwrite(after,
              DrawViewGraph(bridging.graph, bridged_model_of_image, "after: bridged with rotation priors", true));
  return {before, after};
}

// The cameras of a reconstruction, coloured by their bridging part (found by image name).
CameraLayout LayoutOf(const std::string& title, const colmap::Reconstruction& reconstruction,
                      const std::unordered_map<std::string, int>& part_of_name) {
  CameraLayout layout{title, {}, {}, {}};
  for (const colmap::image_t id : reconstruction.RegImageIds()) {
    const colmap::Image& image = reconstruction.Image(id);
    layout.cam_from_world.push_back(image.RotationMatrix());
    layout.centers.push_back(image.ProjectionCenter());
    const auto it = part_of_name.find(image.Name());
    layout.parts.push_back(it == part_of_name.end() ? -1 : it->second);
  }
  return layout;
}

// Stock models (the first four), the bridged model and the ground truth, seen from above.
std::string DrawCameraLayoutPicture(const WorkspacePaths& paths, const std::vector<SparseModel>& stock_models,
                                    const BridgingResult& bridging, const std::string& ground_truth_path) {
  std::unordered_map<std::string, int> part_of_name;
  for (const auto& [id, part] : bridging.bridges.GroupOfImage()) part_of_name[bridging.graph.image_names.at(id)] = part;
  std::vector<CameraLayout> layouts;
  for (size_t m = 0; m < stock_models.size() && m < 4; ++m) {
    layouts.push_back(LayoutOf("stock " + fs::path(stock_models[m].path).filename().string() + " (own frame)",
                               stock_models[m].reconstruction, part_of_name));
  }
  layouts.push_back(LayoutOf("bridged: " + std::to_string(bridging.reconstruction.NumRegImages()) + " images",
                             bridging.reconstruction, part_of_name));
  if (!ground_truth_path.empty()) {
    layouts.push_back(LayoutOf("ground truth", ReadSparseModel(ground_truth_path), part_of_name));
  }
  const std::string picture = (paths.root / "cameras_top_down.png").string();
  cv::imwrite(picture, DrawCameraLayouts(layouts));
  return picture;
}

}  // namespace

void BridgedReconstructionOptions::Check() const {
  pair_selection.Check();
  prior_estimation.Check();
  bridging.Check();
}

BridgedReconstruction RunBridgedReconstruction(const std::string& image_path, const std::string& workspace_path,
                                               const colmap::OptionManager& stock_options,
                                               const BridgedReconstructionOptions& options) {
  if (!options.ground_truth_path.empty()) CheckSparseModelFiles(options.ground_truth_path);
  const WorkspacePaths paths = PrepareWorkspace(image_path, workspace_path);
  const StockStageOptions stock = ResolveStockStageOptions(image_path, paths, stock_options, options);
  std::vector<StageTiming> stages;
  RunStockStages(image_path, paths, stock, &stages);

  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(paths.database);
  const std::vector<SparseModel> stock_models = FindModelFolders(paths.stock).empty()
                                                    ? std::vector<SparseModel>()
                                                    : ReadModelsOfDatabase(paths.stock, names, paths.database);
  RunStage(
      "rotation_prior_estimator", false,
      [&] {
        EstimateRotationPriors(paths.database, image_path, paths.stock, "", options.pair_selection,
                               options.prior_estimation);
        return EXIT_SUCCESS;
      },
      &stages);
  BridgingResult bridging;
  RunStage(
      "model_bridger", false,
      [&] {
        bridging = BridgeModelsIntoFolder(paths.database, image_path, paths.stock, paths.bridged, options.bridging,
                                          stock.mapper, *stock_options.bundle_adjustment);
        return EXIT_SUCCESS;
      },
      &stages);

  BridgedReconstruction result;
  const std::map<ImageId, int> stock_model_of_image = ModelOfImage(stock_models);
  result.summary = BuildReconstructionSummary(image_path, names.size(), stock_models, bridging, paths.bridged, stages);
  if (!options.ground_truth_path.empty()) {
    result.summary["rotation_error"] =
        RotationErrorsAgainst(bridging.reconstruction, bridging.graph, options.ground_truth_path,
                              bridging.bridges.GroupOfImage());
  }
  std::vector<std::string> pictures = DrawViewGraphs(paths, bridging, stock_model_of_image);
  pictures.push_back(DrawCameraLayoutPicture(paths, stock_models, bridging, options.ground_truth_path));
  // model_bridger drew the candidates of its bridges beside the bridged model.
  if (HasBridgeCandidates(bridging.bridges))
    pictures.push_back((fs::path(paths.bridged) / "bridge_candidates.png").string());
  result.summary["pictures"] = pictures;
  WriteFileAtomically((paths.root / "summary.json").string(), result.summary.dump(2) + "\n");
  result.summary_markdown = SummaryMarkdown(result.summary);
  WriteFileAtomically((paths.root / "summary.md").string(), result.summary_markdown);
  result.outputs = {paths.bridged, (paths.root / "summary.md").string()};
  result.outputs.insert(result.outputs.end(), pictures.begin(), pictures.end());
  return result;
}

}  // namespace colmapx
