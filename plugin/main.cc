// colmap-extended: every stock COLMAP 3.8 command plus the plugin commands, in one executable.
#include "exe/colmap.h"
#include "plugin/commands/command_registry.h"

int main(int argc, char** argv) {
  colmapx::RegisterPluginCommands();
  return colmap::RunCommandLine(argc, argv);
}
