// bridged_reconstructor: image folder -> one model. Stock COLMAP stages (feature_extractor,
// exhaustive_matcher, mapper) into WORKSPACE/database.db and WORKSPACE/sparse/stock, then ours:
// rotation priors from the network for the pairs between the stock models and for unregistered images
// (rotation_prior_estimator), rotation averaging + bridging + triangulation + prior-aware bundle
// adjustment (model_bridger) into WORKSPACE/sparse/bridged. Writes WORKSPACE/summary.json and summary.md
// (models before / after, images registered, each bridge and how it was placed, time per stage, and the
// rotation error against --ground_truth_path when given) and view_graph_before.png / view_graph_after.png.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/reconstruction.h"
#include "exe/colmap.h"
#include "exe/feature.h"
#include "exe/sfm.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/sparse_models.h"
#include "plugin/view_graph.h"
#include "plugin/view_graph_drawing.h"
#include "priors/rotation_conventions.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct Stage {
  std::string name;
  double seconds = 0.0;
  int exit_code = 0;
  bool stock = true;  // a stock COLMAP stage (the baseline pipeline ends after mapper)
};

// Runs a command function in this process (not through RunCommandLine, which initializes logging again),
// with arguments[0] the command's name as COLMAP's command table passes it.
int RunStage(const colmap::command_func_t& command, std::vector<std::string> arguments, bool stock,
             std::vector<Stage>* stages) {
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  std::cout << "[bridged_reconstructor] stage " << arguments[0] << std::endl;
  const auto start = std::chrono::steady_clock::now();
  const int code = command(static_cast<int>(argv.size()), argv.data());
  stages->push_back({arguments[0], std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                     code, stock});
  return code;
}

std::map<ImageId, int> ModelOfImage(const std::vector<SparseModel>& models) {
  std::map<ImageId, int> model_of_image;
  for (size_t m = 0; m < models.size(); ++m) {
    for (const ImageId id : models[m].registered_image_ids) model_of_image.emplace(id, static_cast<int>(m));
  }
  return model_of_image;
}

// Relative-rotation errors (gauge-free) of every image pair against a ground-truth model, split into pairs
// that one stock model already held and pairs that the bridging joined (across models, or unregistered).
nlohmann::json RotationErrorsAgainst(const colmap::Reconstruction& model, const std::string& ground_truth_path,
                                     const std::map<ImageId, int>& stock_model_of_image) {
  colmap::Reconstruction truth;
  truth.Read(ground_truth_path);
  struct Pose {
    ImageId id;
    Eigen::Matrix3d estimated, true_rotation;
  };
  std::vector<Pose> poses;
  for (const colmap::image_t id : model.RegImageIds()) {
    const colmap::Image& image = model.Image(id);
    const colmap::Image* true_image = truth.FindImageWithName(image.Name());
    if (true_image == nullptr) continue;
    poses.push_back({id, RotationMatrixFromQuaternion(image.Qvec()), RotationMatrixFromQuaternion(true_image->Qvec())});
  }
  if (poses.size() < 2) return {{"error", "fewer than two images in common with " + ground_truth_path}};
  std::vector<double> within, across;
  for (size_t a = 0; a < poses.size(); ++a) {
    for (size_t b = a + 1; b < poses.size(); ++b) {
      const double error = GeodesicErrorDeg(RelativeRotation(poses[a].estimated, poses[b].estimated),
                                            RelativeRotation(poses[a].true_rotation, poses[b].true_rotation));
      const auto ma = stock_model_of_image.find(poses[a].id), mb = stock_model_of_image.find(poses[b].id);
      const bool same_model =
          ma != stock_model_of_image.end() && mb != stock_model_of_image.end() && ma->second == mb->second;
      (same_model ? within : across).push_back(error);
    }
  }
  const auto describe = [](std::vector<double> errors) -> nlohmann::json {
    if (errors.empty()) return nullptr;
    std::sort(errors.begin(), errors.end());
    return {{"pairs", errors.size()}, {"median_deg", errors[errors.size() / 2]}, {"max_deg", errors.back()}};
  };
  return {{"images_compared", poses.size()},
          {"within_stock_models", describe(within)},
          {"across_bridges", describe(across)},
          {"ground_truth", ground_truth_path}};
}

// Models before and after, priors, placements (bridges.json of model_bridger) and stage times.
nlohmann::json BuildSummary(const std::string& image_path, size_t num_images, const std::vector<SparseModel>& stock_models,
                            const colmap::Reconstruction& result, const std::string& bridged, const ViewGraph& graph,
                            const std::vector<Stage>& stages) {
  nlohmann::json summary;
  summary["image_path"] = image_path;
  summary["num_images"] = num_images;
  summary["stock"]["models"] = nlohmann::json::array();
  summary["stock"]["model_sizes"] = nlohmann::json::array();
  for (const SparseModel& model : stock_models) {
    summary["stock"]["models"].push_back(model.path);
    summary["stock"]["model_sizes"].push_back(model.registered_image_ids.size());
  }
  summary["stock"]["registered"] = ModelOfImage(stock_models).size();
  summary["bridged"]["path"] = bridged;
  summary["bridged"]["registered"] = result.NumRegImages();
  summary["bridged"]["points"] = result.NumPoints3D();
  int num_priors = 0;
  for (const RelativeRotationEdge& edge : graph.edges) num_priors += edge.source == EdgeSource::kRotationPrior;
  summary["num_rotation_priors"] = num_priors;
  std::ifstream bridges_stream(fs::path(bridged) / "bridges.json");
  summary["bridges"] = nlohmann::json::parse(bridges_stream).value("placements", nlohmann::json::array());
  for (const Stage& stage : stages) {
    summary["stages"].push_back(
        {{"name", stage.name}, {"seconds", stage.seconds}, {"exit_code", stage.exit_code}, {"stock", stage.stock}});
  }
  return summary;
}

std::string SummaryMarkdown(const nlohmann::json& summary) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "# bridged_reconstructor summary\n\n"
      << "| | models | images registered (of " << summary["num_images"] << ") |\n|---|---:|---:|\n"
      << "| stock COLMAP mapper | " << summary["stock"]["models"].size() << " (" << summary["stock"]["model_sizes"]
      << ") | " << summary["stock"]["registered"] << " |\n"
      << "| bridged | " << (summary["bridged"]["registered"].get<int>() > 0 ? 1 : 0) << " | "
      << summary["bridged"]["registered"] << " |\n\n";
  if (summary.contains("rotation_error")) {
    const nlohmann::json& error = summary["rotation_error"];
    out << "Relative-rotation error vs ground truth (image pairs):\n\n"
        << "| pairs | count | median° | max° |\n|---|---:|---:|---:|\n";
    for (const char* kind : {"within_stock_models", "across_bridges"}) {
      if (!error.contains(kind) || error[kind].is_null()) continue;
      out << "| " << kind << " | " << error[kind]["pairs"] << " | " << error[kind]["median_deg"].get<double>() << " | "
          << error[kind]["max_deg"].get<double>() << " |\n";
    }
    out << "\n";
  }
  out << "Rotation priors written: " << summary["num_rotation_priors"]
      << "\n\n| bridge placement | images | confidence | what |\n|---|---:|---:|---|\n";
  for (const auto& placement : summary["bridges"]) {
    out << "| " << placement.value("method", "") << " | " << placement.value("num_images", 0) << " | "
        << placement.value("confidence", 0.0) << " | " << placement.value("what", "") << " |\n";
  }
  out << "\n| stage | kind | seconds | exit |\n|---|---|---:|---:|\n";
  for (const auto& stage : summary["stages"]) {
    out << "| " << stage["name"].get<std::string>() << " | " << (stage["stock"].get<bool>() ? "stock" : "ours") << " | "
        << stage["seconds"].get<double>() << " | " << stage["exit_code"] << " |\n";
  }
  return out.str();
}

}  // namespace

int RunBridgedReconstructor(int argc, char** argv) {
  std::string image_path, workspace_path, camera_model = "SIMPLE_RADIAL", camera_params, weights, ground_truth_path;
  bool single_camera = true;
  int num_threads = -1;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path", &image_path);
  options.AddRequiredOption("workspace_path", &workspace_path, "new folder: database.db, sparse/, summary, pictures");
  options.AddDefaultOption("camera_model", &camera_model);
  options.AddDefaultOption("camera_params", &camera_params, "known intrinsics, e.g. fx,fy,cx,cy for PINHOLE");
  options.AddDefaultOption("single_camera", &single_camera);
  options.AddDefaultOption("weights", &weights, "rotation network weights; default: the shipped weights");
  options.AddDefaultOption("ground_truth_path", &ground_truth_path, "a sparse model to report rotation errors against");
  options.AddDefaultOption("num_threads", &num_threads);
  options.Parse(argc, argv);

  try {
    const fs::path workspace(workspace_path);
    if (!fs::is_directory(image_path)) throw std::runtime_error(image_path + ": no such image folder");
    if (fs::exists(workspace / "database.db")) {
      throw std::runtime_error((workspace / "database.db").string() + ": exists; give a new workspace folder");
    }
    fs::create_directories(workspace / "sparse" / "stock");
    const std::string database = (workspace / "database.db").string();
    const std::string stock = (workspace / "sparse" / "stock").string();
    const std::string bridged = (workspace / "sparse" / "bridged").string();
    const std::string threads = std::to_string(num_threads);
    std::vector<Stage> stages;
    std::vector<std::string> extract = {"feature_extractor", "--database_path", database, "--image_path", image_path,
                                        "--ImageReader.single_camera", single_camera ? "1" : "0",
                                        "--ImageReader.camera_model", camera_model, "--SiftExtraction.use_gpu", "0",
                                        "--SiftExtraction.num_threads", threads};
    if (!camera_params.empty()) extract.insert(extract.end(), {"--ImageReader.camera_params", camera_params});
    if (RunStage(colmap::RunFeatureExtractor, extract, true, &stages) != EXIT_SUCCESS) {
      throw std::runtime_error("feature_extractor failed");
    }
    if (RunStage(colmap::RunExhaustiveMatcher,
                 {"exhaustive_matcher", "--database_path", database, "--SiftMatching.use_gpu", "0",
                  "--SiftMatching.num_threads", threads},
                 true, &stages) != EXIT_SUCCESS) {
      throw std::runtime_error("exhaustive_matcher failed");
    }
    // A failing mapper (no model at all, e.g. a pure rotation) is what we are here for: go on.
    RunStage(colmap::RunMapper,
             {"mapper", "--database_path", database, "--image_path", image_path, "--output_path", stock,
              "--Mapper.num_threads", threads},
             true, &stages);

    const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database);
    const std::vector<SparseModel> stock_models =
        FindModelFolders(stock).empty() ? std::vector<SparseModel>() : ReadModelsOfDatabase(stock, names, database);
    std::vector<std::string> estimate = {"rotation_prior_estimator", "--database_path", database, "--image_path",
                                         image_path, "--input_path", stock};
    if (!weights.empty()) estimate.insert(estimate.end(), {"--weights", weights});
    if (RunStage(RunRotationPriorEstimator, estimate, false, &stages) != EXIT_SUCCESS) {
      throw std::runtime_error("rotation_prior_estimator failed");
    }
    if (RunStage(RunModelBridger,
                 {"model_bridger", "--database_path", database, "--image_path", image_path, "--input_path", stock,
                  "--output_path", bridged},
                 false, &stages) != EXIT_SUCCESS) {
      throw std::runtime_error("model_bridger failed");
    }

    // Summary and pictures.
    colmap::Reconstruction result;
    result.Read(bridged);
    const ViewGraph graph = BuildViewGraph(database, stock_models, ViewGraphOptions());
    const std::map<ImageId, int> stock_model_of_image = ModelOfImage(stock_models);
    nlohmann::json summary = BuildSummary(image_path, names.size(), stock_models, result, bridged, graph, stages);
    if (!ground_truth_path.empty()) {
      summary["rotation_error"] = RotationErrorsAgainst(result, ground_truth_path, stock_model_of_image);
    }
    std::map<ImageId, int> bridged_model_of_image;
    for (const colmap::image_t id : result.RegImageIds()) bridged_model_of_image[id] = 0;
    const std::string before = (workspace / "view_graph_before.png").string();
    const std::string after = (workspace / "view_graph_after.png").string();
    cv::imwrite(before, DrawViewGraph(graph, stock_model_of_image, "before: stock COLMAP mapper", false));
    cv::imwrite(after, DrawViewGraph(graph, bridged_model_of_image, "after: bridged with rotation priors", true));
    summary["pictures"] = {before, after};
    WriteFileAtomically((workspace / "summary.json").string(), summary.dump(2) + "\n");
    const std::string markdown = SummaryMarkdown(summary);
    WriteFileAtomically((workspace / "summary.md").string(), markdown);
    std::cout << markdown << "\nOutputs: " << bridged << ", " << (workspace / "summary.md").string() << ", " << before
              << ", " << after << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: bridged_reconstructor: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
