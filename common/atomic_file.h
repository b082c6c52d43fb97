// Writing files and folders so that readers see either what was there before or the whole new thing:
// everything is written under a temporary name beside the target ("<target>.partial-<pid>[.ext]"), then
// renamed over it.
#pragma once

#include <functional>
#include <string>

namespace colmapx {

// The temporary name beside `path`, keeping its extension (writers such as cv::imwrite pick the format by
// it). The same name for one process and one path.
std::string TemporaryPathBeside(const std::string& path);

// Removes the temporaries beside `path` that processes no longer running left (killed before their rename).
void RemoveTemporariesOfEndedProcesses(const std::string& path);

// Calls write(temporary) and renames the temporary over `path`; removes the temporary when either fails.
// Throws std::runtime_error naming `path` when the rename fails; write's own exceptions pass through.
void WriteThroughTemporary(const std::string& path, const std::function<void(const std::string&)>& write);

// Throws std::runtime_error naming the path when it cannot write.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace colmapx
