// Defaults that several stages must agree on, defined once.
#pragma once

namespace colmapx {

// Verified pairs with fewer inlier matches never link two images in COLMAP's mapper
// (Mapper.min_num_matches): below it a pair is "weak" and a rotation prior is wanted.
constexpr int kMinNumVerifiedInliers = 15;

// Standard deviation assumed for a rotation prior stored with neither sigma nor covariance, degrees.
constexpr double kDefaultPriorSigmaDeg = 15.0;

// The source prefix of the network's priors (rotation_prior_estimator): a stored prior with another source
// is more trusted and not replaced; a network prior that failed matching contradicts is not used.
inline constexpr const char* kNetworkPriorSourcePrefix = "rotation_network:";

}  // namespace colmapx
