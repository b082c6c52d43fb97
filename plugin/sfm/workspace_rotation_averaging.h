// Rotation averaging of a COLMAP workspace: the view graph of its database and sparse models
// (view_graph.h), averaged (priors/rotation_averaging.h), written as rotations.txt
// (IMAGE_ID QW QX QY QZ COMPONENT NAME) and edges.csv (per-edge source, sigma, inliers, residual, inlier flag).
#pragma once

#include <ostream>
#include <string>

#include "plugin/sfm/view_graph.h"
#include "priors/rotation_averaging.h"

namespace colmapx {

struct WorkspaceRotations {
  ViewGraph graph;
  RotationAveragingResult result;
};

// Averages and writes both files into `output_path` (a folder, created). Throws std::runtime_error naming
// the database when the graph has no edges, or a bad file.
WorkspaceRotations AverageWorkspaceRotations(const std::string& database_path, const std::string& models_path,
                                             const std::string& output_path, const ViewGraphOptions& graph_options,
                                             const RotationAveragingOptions& averaging_options);

std::string RotationsText(const WorkspaceRotations& rotations);
std::string EdgesCsv(const WorkspaceRotations& rotations);

// Edges and residuals per source, and the components after averaging.
void PrintRotationAveragingSummary(const WorkspaceRotations& rotations, std::ostream& out);

}  // namespace colmapx
