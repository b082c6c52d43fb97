#include "plugin/sfm/workspace_rotation_averaging.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {

namespace fs = std::filesystem;

WorkspaceRotations AverageWorkspaceRotations(const std::string& database_path, const std::string& models_path,
                                             const std::string& output_path, const ViewGraphOptions& graph_options,
                                             const RotationAveragingOptions& averaging_options) {
  RequireFolderOrAbsent(output_path);
  RequireOutputApartFromInputs(output_path, {database_path, models_path});
  if (!models_path.empty()) RequireOutputOutside(output_path, models_path);
  WorkspaceRotations rotations;
  rotations.graph = BuildViewGraph(
      database_path, ReadModelsOfDatabase(models_path, ReadDatabaseImageNames(database_path), database_path),
      graph_options);
  if (rotations.graph.edges.empty()) {
    throw std::runtime_error(database_path + ": the view graph has no edges (no verified pairs, models or priors)");
  }
  rotations.result =
      AverageRotations(rotations.graph.edges, averaging_options, rotations.graph.reference_cam_from_world);
  fs::create_directories(output_path);
  WriteFileAtomically((fs::path(output_path) / "rotations.txt").string(), RotationsText(rotations));
  WriteFileAtomically((fs::path(output_path) / "edges.csv").string(), EdgesCsv(rotations));
  return rotations;
}

std::string RotationsText(const WorkspaceRotations& rotations) {
  std::ostringstream out;
  out << "# cam_from_world rotations from rotation averaging; rotations in different components share no frame\n"
         "# IMAGE_ID QW QX QY QZ COMPONENT NAME\n"
      << std::setprecision(12);
  for (const auto& [id, name] : rotations.graph.image_names) {
    const auto it = rotations.result.cam_from_world.find(id);
    if (it == rotations.result.cam_from_world.end()) continue;
    const QuaternionWxyz q = QuaternionFromRotationMatrix(it->second);
    out << id << " " << q(0) << " " << q(1) << " " << q(2) << " " << q(3) << " "
        << rotations.result.components.component_of.at(id) << " " << name << "\n";
  }
  return out.str();
}

std::string EdgesCsv(const WorkspaceRotations& rotations) {
  const ViewGraph& graph = rotations.graph;
  std::ostringstream out;
  out << "image_id1,image_id2,name1,name2,source,sigma_deg,num_inliers,residual_deg,inlier\n" << std::setprecision(8);
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = graph.edges[e];
    out << edge.image_id1 << "," << edge.image_id2 << "," << graph.image_names.at(edge.image_id1) << ","
        << graph.image_names.at(edge.image_id2) << "," << EdgeSourceName(edge.source) << "," << RadToDeg(edge.sigma_rad)
        << "," << edge.num_inliers << "," << rotations.result.edge_residual_deg[e] << ","
        << (rotations.result.edge_is_inlier[e] ? 1 : 0) << "\n";
  }
  return out.str();
}

void PrintRotationAveragingSummary(const WorkspaceRotations& rotations, std::ostream& out) {
  const ViewGraph& graph = rotations.graph;
  const RotationAveragingResult& result = rotations.result;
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
  if (!graph.contradicted_priors.empty()) {
    const size_t unchecked = std::count_if(graph.contradicted_priors.begin(), graph.contradicted_priors.end(),
                                           [](const ContradictedPrior& prior) { return !prior.matching_tried; });
    out << "Network priors left out (they claim the images overlap by half or more): "
        << graph.contradicted_priors.size() - unchecked << " contradicted by failed matching, " << unchecked
        << " for pairs never matched\n";
  }
  const size_t without_edges = graph.image_names.size() - result.cam_from_world.size();
  if (without_edges > 0) out << "Images without any edge (no rotation): " << without_edges << "\n";
}

}  // namespace colmapx
