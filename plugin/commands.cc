#include "plugin/commands.h"

#include "exe/colmap.h"

namespace colmapx {

void RegisterPluginCommands() {
  colmap::RegisterCommand("rotation_averager", &RunRotationAverager);
  colmap::RegisterCommand("view_graph_analyzer", &RunViewGraphAnalyzer);
}

}  // namespace colmapx
