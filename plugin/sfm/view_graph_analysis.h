// "Why did I get several models?": the connected components of a database's verified-pair graph and of
// the sparse models reconstructed from it, the unregistered images, and the pairs between components.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/defaults.h"
#include "plugin/sfm/verified_pairs.h"
#include "priors/connected_components.h"

namespace colmapx {

struct ModelSummary {
  std::string path;
  std::vector<ImageId> registered_image_ids;  // sorted
  size_t num_points3D = 0;
};

struct ViewGraphAnalysisOptions {
  // Verified pairs with fewer inliers never link images in the mapper (Mapper.min_num_matches).
  int min_num_inliers = kMinNumVerifiedInliers;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct ViewGraphReport {
  std::string database_path;
  std::string models_path;
  int min_num_inliers = 0;
  std::map<ImageId, std::string> image_names;  // every image of the database
  std::vector<TwoViewPair> verified_pairs;     // IsTwoViewPair (verified_pairs.h)
  ConnectedComponents pair_graph;              // all images, joined by verified pairs
  std::vector<ModelSummary> models;
  ConnectedComponents model_components;  // registered images, joined by shared models
  std::vector<ImageId> unregistered_image_ids;
  std::vector<TwoViewPair> pairs_between_models;   // both images registered, different components
  std::vector<TwoViewPair> pairs_of_unregistered;  // at least one image unregistered
};

// Throws std::runtime_error naming the file and the problem. `models_path` is a model folder or a folder
// of model folders (as written by `mapper`); it may be empty to analyse the database alone.
ViewGraphReport AnalyzeViewGraph(const std::string& database_path, const std::string& models_path, int min_num_inliers);

// The analysis, with its JSON report written to `output_path` unless that is empty.
ViewGraphReport AnalyzeViewGraph(const std::string& database_path, const std::string& models_path,
                                 const std::string& output_path, const ViewGraphAnalysisOptions& options);

nlohmann::json ReportToJson(const ViewGraphReport& report);
void PrintReport(const ViewGraphReport& report, std::ostream& out);
const char* TwoViewConfigName(int config);

}  // namespace colmapx
