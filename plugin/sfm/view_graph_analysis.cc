#include "plugin/sfm/view_graph_analysis.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

#include "base/database.h"
#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/option_checks.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/sparse_models.h"

namespace colmapx {

const char* TwoViewConfigName(int config) {
  static const char* const kNames[] = {"UNDEFINED", "DEGENERATE",          "CALIBRATED", "UNCALIBRATED", "PLANAR",
                                       "PANORAMIC", "PLANAR_OR_PANORAMIC", "WATERMARK",  "MULTIPLE"};
  return config >= 0 && config < 9 ? kNames[config] : "UNKNOWN";
}

ViewGraphReport AnalyzeViewGraph(const std::string& database_path, const std::string& models_path,
                                 int min_num_inliers) {
  ViewGraphReport report;
  report.database_path = database_path;
  report.models_path = models_path;
  report.min_num_inliers = min_num_inliers;

  colmap::Database database = OpenDatabaseForReading(database_path);
  std::vector<ImageId> all_ids;
  for (const colmap::Image& image : database.ReadAllImages()) {
    report.image_names[image.ImageId()] = image.Name();
    all_ids.push_back(image.ImageId());
  }
  database.Close();
  std::vector<std::pair<ImageId, ImageId>> edges;
  for (const TwoViewPair& two_view : ReadTwoViewPairs(database_path)) {
    if (!IsVerifiedPair(two_view, min_num_inliers)) continue;
    report.verified_pairs.push_back(two_view);
    edges.emplace_back(two_view.image_id1, two_view.image_id2);
  }
  report.pair_graph = FindConnectedComponents(all_ids, edges);

  std::vector<ImageId> registered;
  std::vector<std::pair<ImageId, ImageId>> model_edges;
  for (const SparseModel& sparse : ReadModelsOfDatabase(models_path, report.image_names, database_path)) {
    ModelSummary model;
    model.path = sparse.path;
    model.registered_image_ids = sparse.registered_image_ids;
    model.num_points3D = sparse.reconstruction.NumPoints3D();
    for (size_t k = 0; k < model.registered_image_ids.size(); ++k) {
      registered.push_back(model.registered_image_ids[k]);
      if (k > 0) model_edges.emplace_back(model.registered_image_ids[0], model.registered_image_ids[k]);
    }
    report.models.push_back(std::move(model));
  }
  std::sort(registered.begin(), registered.end());
  registered.erase(std::unique(registered.begin(), registered.end()), registered.end());
  report.model_components = FindConnectedComponents(registered, model_edges);
  for (const ImageId id : all_ids) {
    if (!std::binary_search(registered.begin(), registered.end(), id)) {
      report.unregistered_image_ids.push_back(id);
    }
  }

  const auto& component_of = report.model_components.component_of;
  for (const TwoViewPair& pair : report.verified_pairs) {
    const auto c1 = component_of.find(pair.image_id1), c2 = component_of.find(pair.image_id2);
    if (c1 == component_of.end() || c2 == component_of.end()) {
      report.pairs_of_unregistered.push_back(pair);
    } else if (c1->second != c2->second) {
      report.pairs_between_models.push_back(pair);
    }
  }
  const auto by_inliers = [](const TwoViewPair& a, const TwoViewPair& b) { return a.num_inliers > b.num_inliers; };
  std::stable_sort(report.pairs_between_models.begin(), report.pairs_between_models.end(), by_inliers);
  std::stable_sort(report.pairs_of_unregistered.begin(), report.pairs_of_unregistered.end(), by_inliers);
  return report;
}

namespace {

nlohmann::json PairsToJson(const std::vector<TwoViewPair>& pairs, const ViewGraphReport& report) {
  nlohmann::json result = nlohmann::json::array();
  for (const TwoViewPair& pair : pairs) {
    const auto& components = report.model_components.component_of;
    const auto component = [&](ImageId id) -> nlohmann::json {
      const auto it = components.find(id);
      return it == components.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second);
    };
    result.push_back({{"image_id1", pair.image_id1},
                      {"image_id2", pair.image_id2},
                      {"name1", report.image_names.at(pair.image_id1)},
                      {"name2", report.image_names.at(pair.image_id2)},
                      {"num_inliers", pair.num_inliers},
                      {"config", TwoViewConfigName(pair.config)},
                      {"model_component1", component(pair.image_id1)},
                      {"model_component2", component(pair.image_id2)}});
  }
  return result;
}

nlohmann::json ComponentsToJson(const ConnectedComponents& components, const ViewGraphReport& report) {
  nlohmann::json result = nlohmann::json::array();
  for (const auto& members : components.components) {
    nlohmann::json names = nlohmann::json::array();
    for (const ImageId id : members) names.push_back(report.image_names.at(id));
    result.push_back({{"num_images", members.size()}, {"image_ids", members}, {"image_names", names}});
  }
  return result;
}

std::string Names(const std::vector<ImageId>& ids, const ViewGraphReport& report, size_t max_names = 6) {
  std::string text;
  for (size_t i = 0; i < ids.size() && i < max_names; ++i) {
    text += (i ? ", " : "") + report.image_names.at(ids[i]);
  }
  if (ids.size() > max_names) text += ", ... (" + std::to_string(ids.size() - max_names) + " more)";
  return text;
}

}  // namespace

nlohmann::json ReportToJson(const ViewGraphReport& report) {
  nlohmann::json models = nlohmann::json::array();
  for (const ModelSummary& model : report.models) {
    models.push_back({{"path", model.path},
                      {"num_registered_images", model.registered_image_ids.size()},
                      {"num_points3D", model.num_points3D},
                      {"registered_image_ids", model.registered_image_ids}});
  }
  nlohmann::json unregistered = nlohmann::json::array();
  for (const ImageId id : report.unregistered_image_ids) {
    unregistered.push_back({{"image_id", id}, {"name", report.image_names.at(id)}});
  }
  return {{"database_path", report.database_path},
          {"models_path", report.models_path},
          {"min_num_inliers", report.min_num_inliers},
          {"num_images", report.image_names.size()},
          {"num_verified_pairs", report.verified_pairs.size()},
          {"verified_pair_graph",
           {{"num_components", report.pair_graph.components.size()},
            {"components", ComponentsToJson(report.pair_graph, report)}}},
          {"models", models},
          {"model_components",
           {{"num_components", report.model_components.components.size()},
            {"components", ComponentsToJson(report.model_components, report)}}},
          {"unregistered_images", unregistered},
          {"pairs_between_model_components", PairsToJson(report.pairs_between_models, report)},
          {"pairs_with_unregistered_images", PairsToJson(report.pairs_of_unregistered, report)}};
}

void PrintReport(const ViewGraphReport& report, std::ostream& out) {
  out << "Database " << report.database_path << ": " << report.image_names.size() << " images, "
      << report.verified_pairs.size() << " verified pairs with >= " << report.min_num_inliers << " inliers\n\n";
  out << "Verified-pair graph: " << report.pair_graph.components.size() << " connected component(s)\n";
  out << "  component | images | members\n";
  for (size_t c = 0; c < report.pair_graph.components.size(); ++c) {
    const auto& members = report.pair_graph.components[c];
    out << "  " << std::setw(9) << c << " | " << std::setw(6) << members.size() << " | " << Names(members, report)
        << "\n";
  }
  out << "\nModels in " << (report.models_path.empty() ? "(none given)" : report.models_path) << ": "
      << report.models.size() << "\n";
  out << "  model | registered | points3D | path\n";
  for (size_t m = 0; m < report.models.size(); ++m) {
    const ModelSummary& model = report.models[m];
    out << "  " << std::setw(5) << m << " | " << std::setw(10) << model.registered_image_ids.size() << " | "
        << std::setw(8) << model.num_points3D << " | " << model.path << "\n";
  }
  out << "Model components (models sharing images joined): " << report.model_components.components.size() << "\n";
  out << "Unregistered images: " << report.unregistered_image_ids.size();
  if (!report.unregistered_image_ids.empty()) out << " (" << Names(report.unregistered_image_ids, report) << ")";
  out << "\n\nVerified pairs between model components: " << report.pairs_between_models.size() << "\n";
  const auto print_pairs = [&](const std::vector<TwoViewPair>& pairs) {
    if (pairs.empty()) return;
    out << "  inliers | config              | image 1 -- image 2\n";
    for (size_t i = 0; i < pairs.size() && i < 20; ++i) {
      out << "  " << std::setw(7) << pairs[i].num_inliers << " | " << std::left << std::setw(19)
          << TwoViewConfigName(pairs[i].config) << std::right << " | " << report.image_names.at(pairs[i].image_id1)
          << " -- " << report.image_names.at(pairs[i].image_id2) << "\n";
    }
    if (pairs.size() > 20) out << "  ... (" << pairs.size() - 20 << " more in the JSON report)\n";
  };
  print_pairs(report.pairs_between_models);
  out << "Verified pairs with unregistered images: " << report.pairs_of_unregistered.size() << "\n";
  print_pairs(report.pairs_of_unregistered);

  out << "\nDiagnosis: ";
  const size_t num_models = report.model_components.components.size();
  if (report.pair_graph.components.size() > 1 && num_models > 1) {
    out << "the verified-pair graph itself is split into " << report.pair_graph.components.size()
        << " components: no two-view geometry links them, so no incremental mapper can join them. "
           "Relative-rotation priors or more overlapping images are needed.\n";
  } else if (num_models > 1) {
    out << "the verified-pair graph is connected, but the mapper could not register across the "
        << report.pairs_between_models.size()
        << " pair(s) between its models (too few inliers or too little baseline).\n";
  } else if (num_models == 1 && report.unregistered_image_ids.empty()) {
    out << "one model with every image.\n";
  } else {
    out << num_models << " model(s); " << report.unregistered_image_ids.size() << " image(s) unregistered.\n";
  }
}

void ViewGraphAnalysisOptions::Check() const { CheckOptionNonNegative("min_num_inliers", min_num_inliers); }

ViewGraphReport AnalyzeViewGraph(const std::string& database_path, const std::string& models_path,
                                 const std::string& output_path, const ViewGraphAnalysisOptions& options) {
  if (!output_path.empty()) RequireOutputApartFromInputs(output_path, {database_path, models_path});
  ViewGraphReport report = AnalyzeViewGraph(database_path, models_path, options.min_num_inliers);
  if (!output_path.empty()) WriteFileAtomically(output_path, ReportToJson(report).dump(2) + "\n");
  return report;
}

}  // namespace colmapx
