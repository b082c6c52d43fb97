// The gravity-factored output of Cai et al. (CVPR 2021): three classification heads over equal angle bins
// of (yaw2 - yaw1, pitch1, pitch2), trained with cross-entropy; the rotation is rebuilt as
// cam2_from_cam1 = CamFromWorld(dyaw, pitch2) CamFromWorld(0, pitch1)^T (model/panorama_pairs.h), roll 0 as
// the crops are made. Both networks use it: DenseCorrVol always, the cascade with head "yaw_pitch_bins".
#pragma once

#include <torch/torch.h>

#include "model/rotation_network_config.h"  // kYawPitchRefinementHalfWindow

namespace colmapx {

// Class labels (B, 3) of (yaw2 - yaw1 wrapped to [-180, 180), pitch1, pitch2) from views (B, 4) in degrees
// (yaw1, pitch1, yaw2, pitch2): with n bins, bin k covers [k, k + 1) * 360 / n - 180 degrees.
torch::Tensor YawPitchBinLabels(const torch::Tensor& views_deg, int bins);

// The sum of the three heads' cross-entropies; logits (B, 3, bins). With label_sigma_deg > 0 each target
// is a circular Gaussian of that width over the bin centres instead of the one-hot bin, so that a
// prediction one bin off costs less than one far off.
torch::Tensor YawPitchBinsLoss(const torch::Tensor& logits, const torch::Tensor& views_deg, double label_sigma_deg = 0);

// (B, 3, bins) logits -> (B, 3) angles in degrees: the most likely bin refined to a sub-bin angle by the
// probability-weighted mean offset of the bins within kYawPitchRefinementHalfWindow of it (circular).
torch::Tensor DecodeYawPitchAnglesDeg(const torch::Tensor& logits);

// (B, 3, bins) logits -> (B, 4) cam2_from_cam1 quaternions (w, x, y, z), float.
torch::Tensor DecodeYawPitchBins(const torch::Tensor& logits);

}  // namespace colmapx
