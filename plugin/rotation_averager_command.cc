#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/view_graph.h"
#include "priors/rotation_averaging.h"
#include "priors/rotation_conventions.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string RotationsText(const ViewGraph& graph, const RotationAveragingResult& result) {
  std::ostringstream out;
  out << "# cam_from_world rotations from rotation averaging; rotations in different components share no frame\n"
         "# IMAGE_ID QW QX QY QZ COMPONENT NAME\n"
      << std::setprecision(12);
  for (const auto& [id, name] : graph.image_names) {
    const auto it = result.cam_from_world.find(id);
    if (it == result.cam_from_world.end()) continue;
    const QuaternionWxyz q = QuaternionFromRotationMatrix(it->second);
    out << id << " " << q(0) << " " << q(1) << " " << q(2) << " " << q(3) << " "
        << result.components.component_of.at(id) << " " << name << "\n";
  }
  return out.str();
}

std::string EdgesCsv(const ViewGraph& graph, const RotationAveragingResult& result) {
  std::ostringstream out;
  out << "image_id1,image_id2,name1,name2,source,sigma_deg,num_inliers,residual_deg,inlier\n" << std::setprecision(8);
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = graph.edges[e];
    out << edge.image_id1 << "," << edge.image_id2 << "," << graph.image_names.at(edge.image_id1) << ","
        << graph.image_names.at(edge.image_id2) << "," << EdgeSourceName(edge.source) << ","
        << edge.sigma_rad * kRadToDeg << "," << edge.num_inliers << "," << result.edge_residual_deg[e] << ","
        << (result.edge_is_inlier[e] ? 1 : 0) << "\n";
  }
  return out.str();
}

void PrintSummary(const ViewGraph& graph, const RotationAveragingResult& result, std::ostream& out) {
  out << "View graph: " << graph.image_names.size() << " images, " << graph.edges.size() << " edges\n";
  out << "  source            | edges | inliers | median residual ° | max residual °\n";
  for (const EdgeSource source : {EdgeSource::kTwoViewGeometry, EdgeSource::kModel, EdgeSource::kRotationPrior}) {
    std::vector<double> residuals;
    int count = 0, inliers = 0;
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      if (graph.edges[e].source != source) continue;
      ++count;
      if (result.edge_is_inlier[e]) ++inliers;
      if (!std::isnan(result.edge_residual_deg[e])) residuals.push_back(result.edge_residual_deg[e]);
    }
    std::sort(residuals.begin(), residuals.end());
    out << "  " << std::left << std::setw(17) << EdgeSourceName(source) << std::right << " | " << std::setw(5) << count
        << " | " << std::setw(7) << inliers << " | " << std::setw(17) << std::fixed << std::setprecision(3)
        << (residuals.empty() ? 0.0 : residuals[residuals.size() / 2]) << " | " << std::setw(14)
        << (residuals.empty() ? 0.0 : residuals.back()) << "\n";
  }
  out << "Components after averaging: " << result.components.components.size() << " (images:";
  for (const auto& members : result.components.components) out << " " << members.size();
  out << ")\n";
  const size_t without_edges = graph.image_names.size() - result.cam_from_world.size();
  if (without_edges > 0) out << "Images without any edge (no rotation): " << without_edges << "\n";
}

}  // namespace

int RunRotationAverager(int argc, char** argv) {
  std::string database_path;
  std::string input_path;
  std::string output_path;
  ViewGraphOptions graph_options;
  RotationAveragingOptions averaging_options;

  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddRequiredOption("output_path", &output_path, "folder for rotations.txt and edges.csv");
  options.AddDefaultOption("ViewGraph.min_num_inliers", &graph_options.min_num_inliers);
  options.AddDefaultOption("ViewGraph.two_view_sigma_deg_at_100_inliers",
                           &graph_options.two_view_sigma_deg_at_100_inliers);
  options.AddDefaultOption("ViewGraph.min_two_view_sigma_deg", &graph_options.min_two_view_sigma_deg);
  options.AddDefaultOption("ViewGraph.model_sigma_deg", &graph_options.model_sigma_deg);
  options.AddDefaultOption("ViewGraph.default_prior_sigma_deg", &graph_options.default_prior_sigma_deg);
  options.AddDefaultOption("ViewGraph.use_two_view_geometries", &graph_options.use_two_view_geometries);
  options.AddDefaultOption("ViewGraph.use_models", &graph_options.use_models);
  options.AddDefaultOption("ViewGraph.use_rotation_priors", &graph_options.use_rotation_priors);
  options.AddDefaultOption("RotationAveraging.max_edge_error_deg", &averaging_options.max_edge_error_deg);
  options.AddDefaultOption("RotationAveraging.outlier_sigma_multiple", &averaging_options.outlier_sigma_multiple);
  options.AddDefaultOption("RotationAveraging.refine_with_ceres", &averaging_options.refine_with_ceres);
  options.AddDefaultOption("RotationAveraging.num_threads", &averaging_options.num_threads);
  options.Parse(argc, argv);

  try {
    namespace fs = std::filesystem;
    if (fs::exists(output_path) && !fs::is_directory(output_path)) {
      throw std::runtime_error(output_path + ": exists and is not a folder");
    }
    const std::vector<SparseModel> models =
        ReadModelsOfDatabase(input_path, ReadDatabaseImageNames(database_path), database_path);
    const ViewGraph graph = BuildViewGraph(database_path, models, graph_options);
    if (graph.edges.empty()) {
      throw std::runtime_error(database_path + ": the view graph has no edges (no verified pairs, models or priors)");
    }
    const RotationAveragingResult result =
        AverageRotations(graph.edges, averaging_options, graph.reference_cam_from_world);
    PrintSummary(graph, result, std::cout);
    fs::create_directories(output_path);
    WriteFileAtomically((fs::path(output_path) / "rotations.txt").string(), RotationsText(graph, result));
    WriteFileAtomically((fs::path(output_path) / "edges.csv").string(), EdgesCsv(graph, result));
    std::cout << "Rotations: " << (fs::path(output_path) / "rotations.txt").string()
              << "\nPer-edge residuals: " << (fs::path(output_path) / "edges.csv").string() << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_averager: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
