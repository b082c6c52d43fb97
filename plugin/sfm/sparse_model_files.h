// Reading a sparse model folder that a user names: its binary files are checked for structure first, because
// COLMAP's reader trusts them (a damaged or foreign file aborts the process or allocates without bound).
#pragma once

#include <filesystem>

#include "base/reconstruction.h"

namespace colmapx {

// Throws std::runtime_error naming the file and the problem when the folder does not hold a complete model
// (cameras, images and points3D, all .bin or all .txt) or a binary file is truncated, has trailing bytes, an
// unknown camera model, or a reference to a camera, image, keypoint or point that it does not hold; or a
// text cameras.txt line has an unknown camera model name or the wrong number of parameters.
void CheckSparseModelFiles(const std::filesystem::path& folder);

// The model of `folder`, checked by CheckSparseModelFiles.
colmap::Reconstruction ReadSparseModel(const std::filesystem::path& folder);

}  // namespace colmapx
