// COLMAP's own reconstruction stages, called as functions with COLMAP's option structs: what the stock
// feature_extractor, exhaustive_matcher and mapper commands run.
#pragma once

#include <string>

#include "base/image_reader.h"
#include "controllers/incremental_mapper.h"
#include "feature/matching.h"
#include "feature/sift.h"

namespace colmapx {

// Throws std::runtime_error for an unknown camera model or parameters that do not fit it.
void ExtractFeatures(const colmap::ImageReaderOptions& reader_options,
                     const colmap::SiftExtractionOptions& sift_options);

void MatchExhaustively(const std::string& database_path, const colmap::ExhaustiveMatchingOptions& matching_options,
                       const colmap::SiftMatchingOptions& sift_options);

// Incremental mapping into OUTPUT_PATH/0, /1, ... (mapper's layout); returns the number of models, 0 when
// the mapper made none (a pure rotation, for one).
size_t MapIncrementally(const std::string& database_path, const std::string& image_path, const std::string& output_path,
                        const colmap::IncrementalMapperOptions& mapper_options);

}  // namespace colmapx
