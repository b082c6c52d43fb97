#include "plugin/commands/command_support.h"

#include <cstdlib>
#include <exception>
#include <iostream>

namespace colmapx {

int RunCommandBody(const std::string& command, const std::function<void()>& body) {
  try {
    body();
  } catch (const std::exception& error) {
    std::cerr << "ERROR: " << command << ": " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

std::string JoinedCommandLine(int argc, char** argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) line += (k ? " " : "") + std::string(argv[k]);
  return line;
}

}  // namespace colmapx
