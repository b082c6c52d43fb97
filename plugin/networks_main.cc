// colmap-extended-networks: colmap-extended with the commands that run a network (LibTorch) in its own
// process; colmap-extended forwards those commands here.
#include "exe/colmap.h"
#include "plugin/commands/network_command_registry.h"

int main(int argc, char** argv) {
  colmapx::RegisterPluginCommandsWithNetworks();
  return colmap::RunCommandLine(argc, argv);
}
