// What every plugin command shares after parsing its options.
#pragma once

#include <functional>
#include <string>

namespace colmapx {

// Runs `body` (options checks, then the work) and returns EXIT_SUCCESS; an exception becomes
// "ERROR: COMMAND: what" on stderr and EXIT_FAILURE.
int RunCommandBody(const std::string& command, const std::function<void()>& body);

// The command line as typed (argv joined by spaces), for records such as the weights' sidecar.
std::string JoinedCommandLine(int argc, char** argv);

}  // namespace colmapx
