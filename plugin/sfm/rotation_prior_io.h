// The rotation_priors table of a COLMAP database to and from the exchange formats of priors/prior_formats.h.
#pragma once

#include <string>
#include <vector>

#include "common/defaults.h"

namespace colmapx {

struct RotationPriorExportOptions {
  std::string format = "glomap";  // glomap, 1dsfm, g2o or json
  // Sigma written for priors stored without one where the format needs a value (g2o), degrees.
  double default_sigma_deg = kDefaultPriorSigmaDeg;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct RotationPriorImportOptions {
  std::string format = "glomap";  // glomap, 1dsfm, g2o or json
  std::string source;             // source written for priors that name none; empty: "imported:FORMAT"

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct ExportedRotationPriors {
  size_t num_priors = 0;
  std::vector<std::string> files;  // the paths written
};

// Writes the files of one export into `output_path` (a folder, created). Throws std::runtime_error naming
// a missing database or an output that is not a folder.
ExportedRotationPriors ExportRotationPriors(const std::string& database_path, const std::string& output_path,
                                            const RotationPriorExportOptions& options);

// Reads the files of one export from `input_path`, or the shard folders of one sharded
// rotation_prior_estimator run (priors/prior_shards.h: all of them, or nothing), and writes every prior in
// one transaction; returns the count. Every image name is resolved before anything is written. Throws
// std::runtime_error naming the bad file or image.
size_t ImportRotationPriors(const std::string& database_path, const std::string& input_path,
                            const RotationPriorImportOptions& options);

}  // namespace colmapx
