#include "plugin/pipeline/bridged_reconstruction_summary.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "plugin/sfm/sparse_model_files.h"

namespace colmapx {
namespace {

nlohmann::json DescribeErrors(std::vector<double> errors) {
  if (errors.empty()) return nullptr;
  std::sort(errors.begin(), errors.end());
  return {{"pairs", errors.size()}, {"median_deg", errors[errors.size() / 2]}, {"max_deg", errors.back()}};
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

nlohmann::json PriorErrorsAgainst(const ViewGraph& graph, const colmap::Reconstruction& truth) {
  std::vector<double> errors, sigmas;
  for (const RelativeRotationEdge& edge : graph.edges) {
    if (edge.source != EdgeSource::kRotationPrior) continue;
    const colmap::Image* image1 = truth.FindImageWithName(graph.image_names.at(edge.image_id1));
    const colmap::Image* image2 = truth.FindImageWithName(graph.image_names.at(edge.image_id2));
    if (image1 == nullptr || image2 == nullptr) continue;
    errors.push_back(GeodesicErrorDeg(edge.cam2_from_cam1, RelativeRotation(image1->RotationMatrix(),
                                                                             image2->RotationMatrix())));
    sigmas.push_back(RadToDeg(edge.sigma_rad));
  }
  nlohmann::json described = DescribeErrors(errors);
  if (!described.is_null()) described["median_sigma_deg"] = Median(sigmas);
  return described;
}

}  // namespace

std::map<ImageId, int> ModelOfImage(const std::vector<SparseModel>& models) {
  std::map<ImageId, int> model_of_image;
  for (size_t m = 0; m < models.size(); ++m) {
    for (const ImageId id : models[m].registered_image_ids) model_of_image.emplace(id, static_cast<int>(m));
  }
  return model_of_image;
}

nlohmann::json RotationErrorsAgainst(const colmap::Reconstruction& reconstruction, const ViewGraph& graph,
                                     const std::string& ground_truth_path,
                                     const std::unordered_map<ImageId, int>& group_of_image) {
  const colmap::Reconstruction truth = ReadSparseModel(ground_truth_path);
  struct Pose {
    ImageId id;
    Eigen::Matrix3d estimated, true_rotation;
  };
  std::vector<Pose> poses;
  for (const colmap::image_t id : reconstruction.RegImageIds()) {
    const colmap::Image& image = reconstruction.Image(id);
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
      const auto ga = group_of_image.find(poses[a].id), gb = group_of_image.find(poses[b].id);
      const bool same_group = ga != group_of_image.end() && gb != group_of_image.end() && ga->second == gb->second;
      (same_group ? within : across).push_back(error);
    }
  }
  return {{"images_compared", poses.size()},
          {"within_groups", DescribeErrors(within)},
          {"across_bridges", DescribeErrors(across)},
          {"rotation_priors", PriorErrorsAgainst(graph, truth)},
          {"ground_truth", ground_truth_path}};
}

nlohmann::json BuildReconstructionSummary(const std::string& image_path, size_t num_images,
                                          const std::vector<SparseModel>& stock_models, const BridgingResult& bridging,
                                          const std::string& bridged_path, const std::vector<StageTiming>& stages) {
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
  summary["bridged"]["path"] = bridged_path;
  summary["bridged"]["registered"] = bridging.reconstruction.NumRegImages();
  summary["bridged"]["points"] = bridging.reconstruction.NumPoints3D();
  summary["kept_apart"]["parts"] = 0;
  summary["kept_apart"]["images"] = 0;
  for (size_t g = 0; g < bridging.bridges.groups.size(); ++g) {
    if (IsInBridgedModel(bridging.bridges.decisions[g].verdict)) continue;
    summary["kept_apart"]["parts"] = summary["kept_apart"]["parts"].get<int>() + 1;
    summary["kept_apart"]["images"] =
        summary["kept_apart"]["images"].get<int>() + static_cast<int>(bridging.bridges.groups[g].image_ids.size());
  }
  int num_priors = 0;
  for (const RelativeRotationEdge& edge : bridging.graph.edges) num_priors += edge.source == EdgeSource::kRotationPrior;
  summary["num_rotation_priors"] = num_priors;
  const nlohmann::json bridges = BridgesToJson(bridging);
  summary["contradicted_network_priors"] = bridges["contradicted_network_priors"];
  summary["verdict"] = bridges["verdict"];
  summary["all_bridged"] = bridges["all_bridged"];
  summary["decisions"] = bridges["decisions"];
  summary["bridges"] = bridges["placements"];
  summary["unbridged"] = bridges["unbridged"];
  for (const StageTiming& stage : stages) {
    summary["stages"].push_back(
        {{"name", stage.name}, {"seconds", stage.seconds}, {"exit_code", stage.exit_code}, {"stock", stage.stock}});
  }
  return summary;
}

std::string SummaryMarkdown(const nlohmann::json& summary) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "# bridged_reconstructor summary\n\n"
      << "**" << summary["verdict"].get<std::string>() << "**\n\n"
      << "| | models | images registered (of " << summary["num_images"] << ") |\n|---|---:|---:|\n"
      << "| stock COLMAP mapper | " << summary["stock"]["models"].size() << " (" << summary["stock"]["model_sizes"]
      << ") | " << summary["stock"]["registered"] << " |\n"
      << "| bridged model | " << (summary["bridged"]["registered"].get<int>() > 0 ? 1 : 0) << " | "
      << summary["bridged"]["registered"] << " |\n";
  if (summary["kept_apart"]["parts"].get<int>() > 0) {
    out << "| kept apart (not bridged) | " << summary["kept_apart"]["parts"] << " | " << summary["kept_apart"]["images"]
        << " |\n";
  }
  out << "\n";
  if (summary.contains("rotation_error")) {
    const nlohmann::json& error = summary["rotation_error"];
    out << "Relative-rotation error vs ground truth (image pairs):\n\n"
        << "| pairs | count | median° | max° |\n|---|---:|---:|---:|\n";
    for (const char* kind : {"within_groups", "across_bridges", "rotation_priors"}) {
      if (!error.contains(kind) || error[kind].is_null()) continue;
      out << "| " << kind << " | " << error[kind]["pairs"] << " | " << error[kind]["median_deg"].get<double>() << " | "
          << error[kind]["max_deg"].get<double>() << " |\n";
    }
    out << "\n";
    if (error.contains("rotation_priors") && !error["rotation_priors"].is_null()) {
      out << "The rotation priors kept (row rotation_priors: each one against the ground truth) claim a median "
             "sigma of "
          << error["rotation_priors"]["median_sigma_deg"].get<double>() << "°.\n\n";
    }
  }
  out << "Rotation priors used: " << summary["num_rotation_priors"];
  if (!summary["contradicted_network_priors"].empty()) {
    out << " (left out: " << summary["contradicted_network_priors"].size()
        << " network priors that claim the images overlap by half or more, where exhaustive matching found no "
           "verified geometry)";
  }
  out << "\n\n| part | images | decision | pairs across | agreeing | sigma° | Manhattan candidates | reason "
         "|\n|---|---:|---|---:|---:|---:|---|---|\n";
  for (const auto& decision : summary["decisions"]) {
    const bool has_consensus = decision.contains("consensus");
    out << "| " << decision["what"].get<std::string>() << " | " << decision["num_images"] << " | "
        << decision["decision"].get<std::string>() << " | "
        << (has_consensus ? decision["consensus"]["pairs"].dump() : "") << " | "
        << (has_consensus ? decision["consensus"]["inliers"].dump() : "") << " | ";
    if (has_consensus) out << decision["sigma_deg"].get<double>();
    out << " | " << (decision.contains("manhattan") ? decision["manhattan"]["status"].get<std::string>() : "") << " | "
        << decision.value("reason", "") << " |\n";
  }
  out << "\n| bridge placement | images | confidence | what |\n|---|---:|---:|---|\n";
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

}  // namespace colmapx
