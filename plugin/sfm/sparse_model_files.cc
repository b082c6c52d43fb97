#include "plugin/sfm/sparse_model_files.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "base/camera_models.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

// Little-endian reads that never pass the end of the file (COLMAP's layout, base/reconstruction.cc). The
// file is read whole first: a model of 1,000 images names some 700,000 keypoints, and a seek per keypoint on
// the stream took a system call each.
class CheckedBinaryFile {
 public:
  explicit CheckedBinaryFile(const fs::path& path) : path_(path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) Fail("cannot read");
    bytes_.resize(fs::file_size(path));
    if (!file.read(bytes_.data(), static_cast<std::streamsize>(bytes_.size()))) Fail("cannot read");
  }

  template <typename T>
  T Read() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  void Skip(uint64_t bytes) {
    Need(bytes);
    position_ += bytes;
  }
  // A count of records of at least `record_bytes` each, checked against what is left of the file.
  uint64_t ReadCount(uint64_t record_bytes, const char* what) {
    const uint64_t count = Read<uint64_t>();
    if (count > Remaining() / record_bytes) Fail(std::to_string(count) + " " + what + " do not fit in the file");
    return count;
  }
  void ReadName() {
    char c = 1;
    while (c != '\0') c = Read<char>();
  }
  void RequireEnd() {
    if (Remaining() != 0) Fail(std::to_string(Remaining()) + " bytes after the last record");
  }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw std::runtime_error(path_.string() + ": " + problem + "; not a COLMAP model file");
  }

 private:
  uint64_t Remaining() const { return bytes_.size() - position_; }
  void Need(uint64_t bytes) {
    if (bytes > Remaining()) Fail("ends inside a record");
  }

  fs::path path_;
  std::vector<char> bytes_;
  uint64_t position_ = 0;
};

std::unordered_set<colmap::camera_t> CheckCameras(const fs::path& path) {
  CheckedBinaryFile file(path);
  std::unordered_set<colmap::camera_t> ids;
  const uint64_t count = file.ReadCount(24, "cameras");
  for (uint64_t i = 0; i < count; ++i) {
    const auto id = file.Read<colmap::camera_t>();
    const int model_id = file.Read<int>();
    if (!colmap::ExistsCameraModelWithId(model_id)) file.Fail("camera " + std::to_string(id) + " has no camera model");
    file.Skip(16 + 8 * colmap::CameraModelNumParams(model_id));
    if (!ids.insert(id).second) file.Fail("camera " + std::to_string(id) + " appears twice");
  }
  file.RequireEnd();
  return ids;
}

// Image id -> number of keypoints; every point id the images name goes into `point_ids`.
std::unordered_map<colmap::image_t, uint64_t> CheckImages(const fs::path& path,
                                                          const std::unordered_set<colmap::camera_t>& cameras,
                                                          std::unordered_set<colmap::point3D_t>* point_ids) {
  CheckedBinaryFile file(path);
  std::unordered_map<colmap::image_t, uint64_t> num_points2D;
  const uint64_t count = file.ReadCount(73, "images");
  for (uint64_t i = 0; i < count; ++i) {
    const auto id = file.Read<colmap::image_t>();
    const std::string image = "image " + std::to_string(id);
    double pose[7];
    for (double& value : pose) value = file.Read<double>();
    if (!Eigen::Map<Eigen::Matrix<double, 7, 1>>(pose).allFinite() || Eigen::Map<Eigen::Vector4d>(pose).norm() == 0.0) {
      file.Fail(image + " has no valid pose");
    }
    if (!cameras.count(file.Read<colmap::camera_t>())) file.Fail(image + " names a camera that is not in the model");
    file.ReadName();
    const uint64_t num = file.ReadCount(24, "keypoints");
    for (uint64_t j = 0; j < num; ++j) {
      file.Skip(16);
      const auto point_id = file.Read<colmap::point3D_t>();
      if (point_id != colmap::kInvalidPoint3DId) point_ids->insert(point_id);
    }
    if (!num_points2D.emplace(id, num).second) file.Fail(image + " appears twice");
  }
  file.RequireEnd();
  return num_points2D;
}

void CheckPoints(const fs::path& path, const std::unordered_map<colmap::image_t, uint64_t>& num_points2D,
                 const std::unordered_set<colmap::point3D_t>& referenced) {
  CheckedBinaryFile file(path);
  std::unordered_set<colmap::point3D_t> ids;
  const uint64_t count = file.ReadCount(51, "points");
  for (uint64_t i = 0; i < count; ++i) {
    const auto id = file.Read<colmap::point3D_t>();
    file.Skip(3 * 8 + 3 + 8);
    const uint64_t track_length = file.ReadCount(8, "track elements");
    for (uint64_t j = 0; j < track_length; ++j) {
      const auto image_id = file.Read<colmap::image_t>();
      const auto point2D_idx = file.Read<colmap::point2D_t>();
      const auto image = num_points2D.find(image_id);
      if (image == num_points2D.end() || point2D_idx >= image->second) {
        file.Fail("point " + std::to_string(id) + " names a keypoint that is not in the model");
      }
    }
    if (!ids.insert(id).second) file.Fail("point " + std::to_string(id) + " appears twice");
  }
  file.RequireEnd();
  for (const colmap::point3D_t id : referenced) {
    if (!ids.count(id)) file.Fail("point " + std::to_string(id) + ", which an image names, is missing");
  }
}

// COLMAP's text reader CHECK-aborts on an unknown camera model name and on a parameter count that does not
// fit the model; its other failures are exceptions that ReadSparseModel reports.
void CheckCamerasText(const fs::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path.string() + ": cannot read");
  std::unordered_set<colmap::camera_t> ids;
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    const size_t first = line.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || line[first] == '#') continue;  // as COLMAP, after trimming
    const auto fail = [&](const std::string& problem) {
      throw std::runtime_error(path.string() + ":" + std::to_string(number) + ": " + problem +
                               "; not a COLMAP cameras.txt line (CAMERA_ID MODEL WIDTH HEIGHT PARAMS[])");
    };
    std::istringstream fields(line);
    long long id = 0, width = 0, height = 0;
    std::string model;
    if (!(fields >> id >> model >> width >> height)) fail("expected CAMERA_ID MODEL WIDTH HEIGHT");
    if (id < 0 || id > std::numeric_limits<colmap::camera_t>::max()) fail("camera id " + std::to_string(id));
    if (width <= 0 || height <= 0) fail("image size " + std::to_string(width) + "x" + std::to_string(height));
    if (!colmap::ExistsCameraModelWithName(model)) fail("no camera model named '" + model + "'");
    std::vector<double> params;
    for (std::string value; fields >> value;) {
      char* end = nullptr;
      params.push_back(std::strtod(value.c_str(), &end));
      if (*end != '\0' || !std::isfinite(params.back())) fail("parameter '" + value + "' is not a finite number");
    }
    const size_t expected = colmap::CameraModelNumParams(colmap::CameraModelNameToId(model));
    if (params.size() != expected) {
      fail(model + " has " + std::to_string(expected) + " parameters, not " + std::to_string(params.size()));
    }
    if (!ids.insert(static_cast<colmap::camera_t>(id)).second) fail("camera " + std::to_string(id) + " appears twice");
  }
}

bool HoldsAll(const fs::path& folder, const std::string& extension) {
  for (const char* name : {"cameras", "images", "points3D"}) {
    if (!fs::is_regular_file(folder / (name + extension))) return false;
  }
  return true;
}

}  // namespace

void CheckSparseModelFiles(const fs::path& folder) {
  if (HoldsAll(folder, ".bin")) {
    const auto cameras = CheckCameras(folder / "cameras.bin");
    std::unordered_set<colmap::point3D_t> point_ids;
    const auto num_points2D = CheckImages(folder / "images.bin", cameras, &point_ids);
    CheckPoints(folder / "points3D.bin", num_points2D, point_ids);
  } else if (HoldsAll(folder, ".txt")) {
    CheckCamerasText(folder / "cameras.txt");
  } else {
    throw std::runtime_error(folder.string() +
                             ": not a sparse model (it needs cameras, images and points3D, all .bin or all .txt)");
  }
}

colmap::Reconstruction ReadSparseModel(const fs::path& folder) {
  CheckSparseModelFiles(folder);
  colmap::Reconstruction reconstruction;
  try {
    reconstruction.Read(folder.string());
  } catch (const std::exception& error) {
    throw std::runtime_error(folder.string() + ": not a readable sparse model (" + error.what() + ")");
  }
  return reconstruction;
}

}  // namespace colmapx
