// colmap-extended: every stock COLMAP 3.8 command plus the plugin commands; those that run a network are
// run by colmap-extended-networks (plugin/commands/command_registry.h).
#include "exe/colmap.h"
#include "plugin/commands/command_registry.h"

int main(int argc, char** argv) {
  colmapx::RegisterPluginCommands();
  return colmap::RunCommandLine(argc, argv);
}
