#include "plugin/pipeline/stock_stages.h"

#include <filesystem>
#include <stdexcept>

#include "base/camera_models.h"
#include "base/reconstruction_manager.h"
#include "feature/extraction.h"
#include "util/misc.h"

namespace colmapx {

void ExtractFeatures(const colmap::ImageReaderOptions& reader_options,
                     const colmap::SiftExtractionOptions& sift_options) {
  if (!colmap::ExistsCameraModelWithName(reader_options.camera_model)) {
    throw std::runtime_error("--ImageReader.camera_model " + reader_options.camera_model + ": no such camera model");
  }
  const std::vector<double> params = colmap::CSVToVector<double>(reader_options.camera_params);
  if (!params.empty() &&
      !colmap::CameraModelVerifyParams(colmap::CameraModelNameToId(reader_options.camera_model), params)) {
    throw std::runtime_error("--ImageReader.camera_params " + reader_options.camera_params + ": not parameters of " +
                             reader_options.camera_model);
  }
  if (sift_options.use_gpu) throw std::runtime_error("--SiftExtraction.use_gpu 1: this build has no GPU SIFT");
  colmap::SiftFeatureExtractor extractor(reader_options, sift_options);
  extractor.Start();
  extractor.Wait();
}

void MatchExhaustively(const std::string& database_path, const colmap::ExhaustiveMatchingOptions& matching_options,
                       const colmap::SiftMatchingOptions& sift_options) {
  if (sift_options.use_gpu) throw std::runtime_error("--SiftMatching.use_gpu 1: this build has no GPU SIFT");
  colmap::ExhaustiveFeatureMatcher matcher(matching_options, sift_options, database_path);
  matcher.Start();
  matcher.Wait();
}

size_t MapIncrementally(const std::string& database_path, const std::string& image_path, const std::string& output_path,
                        const colmap::IncrementalMapperOptions& mapper_options) {
  colmap::ReconstructionManager reconstructions;
  colmap::IncrementalMapperController mapper(&mapper_options, image_path, database_path, &reconstructions);
  mapper.Start();
  mapper.Wait();
  for (size_t k = 0; k < reconstructions.Size(); ++k) {
    const std::string folder = (std::filesystem::path(output_path) / std::to_string(k)).string();
    std::filesystem::create_directories(folder);
    reconstructions.Get(k).Write(folder);
  }
  return reconstructions.Size();
}

}  // namespace colmapx
