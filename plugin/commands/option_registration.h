// The command-line options of every options struct, one Add...Options per struct, COLMAP-style
// (--Section.option value). Defaults are the structs' own.
#pragma once

#include <string>

#include "util/option_manager.h"
#include "util/types.h"

#include "plugin/sfm/model_bridging.h"
#include "plugin/sfm/prior_pair_selection.h"
#include "plugin/sfm/rotation_prior_io.h"
#include "plugin/sfm/view_graph.h"
#include "plugin/sfm/view_graph_analysis.h"
#include "priors/rotation_averaging.h"

namespace colmapx {

void AddViewGraphOptions(colmap::OptionManager& options, ViewGraphOptions* view_graph);
void AddRotationAveragingOptions(colmap::OptionManager& options, RotationAveragingOptions* averaging);
void AddPriorPairSelectionOptions(colmap::OptionManager& options, PriorPairSelectionOptions* selection);
// Bridging.*, with the ViewGraph.* and RotationAveraging.* options of the averaging it runs.
void AddModelBridgingOptions(colmap::OptionManager& options, ModelBridgingOptions* bridging);
void AddViewGraphAnalysisOptions(colmap::OptionManager& options, ViewGraphAnalysisOptions* analysis);
void AddRotationPriorExportOptions(colmap::OptionManager& options, RotationPriorExportOptions* exporting);
void AddRotationPriorImportOptions(colmap::OptionManager& options, RotationPriorImportOptions* importing);
// COLMAP's BundleAdjustment.* options, for the adjustment of a bridged model: its parts arrive already
// adjusted, so the solver stops when an iteration improves the cost by less than a millionth (Ceres's own
// default; COLMAP's 0 runs until the parameters stop moving, 30 iterations on a 1,000-image model for a
// 5e-5 gain). --BundleAdjustment.function_tolerance overrides it.
void AddBridgedModelAdjustmentOptions(colmap::OptionManager& options);

}  // namespace colmapx
