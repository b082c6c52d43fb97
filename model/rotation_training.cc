#include "model/rotation_training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/atomic_file.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/statistics.h"
#include "model/attention_correspondence.h"
#include "model/image_io.h"
#include "model/mixed_precision.h"
#include "model/network_input.h"
#include "model/pair_augmentation.h"
#include "model/quaternion_loss.h"
#include "model/quaternion_rows.h"
#include "model/rotation_weights.h"
#include "model/yaw_pitch_bins.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

int64_t ReadCheckpointStep(const fs::path& folder) {
  const fs::path sidecar = SidecarPath((folder / "last.pt").string());
  if (!fs::exists(sidecar) || !fs::exists(folder / "last.optimizer.pt")) return 0;
  std::ifstream stream(sidecar);
  return nlohmann::json::parse(stream).value("step", int64_t{0});
}

void SaveCheckpoint(TrainableNetwork& network, torch::optim::Adam& optimizer, const fs::path& folder, int64_t step,
                    nlohmann::json sidecar) {
  WriteThroughTemporary((folder / "last.optimizer.pt").string(),
                        [&](const std::string& temporary) { torch::save(optimizer, temporary); });
  sidecar["step"] = step;
  network.Save((folder / "last.pt").string(), sidecar);  // the sidecar (with step) goes last
}

// The validation loss is the quaternion loss of the predictions for every network, so runs compare.
std::string ValidationSummary(TrainableNetwork& network, const PairDataset& val, std::ofstream& log_csv, int64_t step,
                              double train_loss, double ms_per_pair) {
  const torch::Tensor predicted = PredictPairs(network, val);
  const double val_loss = SignInvariantQuaternionLoss(predicted, val.cam2_from_cam1).item<double>();
  const std::vector<double> errors = GeodesicErrorsDeg(predicted, val.cam2_from_cam1);
  std::ostringstream text;
  text << std::fixed << std::setprecision(4) << "step " << step << " val loss " << val_loss << std::setprecision(2);
  log_csv << step << "," << train_loss << "," << val_loss;
  for (const OverlapClass c : {OverlapClass::kLarge, OverlapClass::kSmall, OverlapClass::kNone}) {
    std::vector<double> of_class;
    for (size_t k = 0; k < errors.size(); ++k) {
      if (val.overlap[k] == c) of_class.push_back(errors[k]);
    }
    const double median = Median(of_class);
    const auto share_within = [&](double limit_deg) {
      const auto count = std::count_if(of_class.begin(), of_class.end(), [&](double e) { return e <= limit_deg; });
      return of_class.empty() ? 0.0 : 100.0 * count / of_class.size();
    };
    text << " | " << OverlapClassName(c) << " median " << median << " deg, " << share_within(10.0) << " % <= 10";
    log_csv << "," << median << "," << share_within(10.0) << "," << share_within(30.0);
  }
  log_csv << "," << ms_per_pair << std::endl;
  return text.str() + network.ValidationDiagnostics(val);
}

}  // namespace

PairDataset PairDataset::FromPairs(const std::vector<PairRecord>& pairs, int image_size) {
  PairDataset data;
  const int64_t n = static_cast<int64_t>(pairs.size());
  data.images1 = torch::empty({n, 3, image_size, image_size}, torch::kUInt8);
  data.images2 = torch::empty({n, 3, image_size, image_size}, torch::kUInt8);
  data.cam2_from_cam1 = torch::empty({n, 4}, torch::kFloat32);
  data.views_deg = torch::empty({n, 4}, torch::kFloat32);
  for (int64_t k = 0; k < n; ++k) {
    const PairRecord& pair = pairs[k];
    for (const auto& [path, target] :
         {std::pair{pair.image1_path, data.images1}, std::pair{pair.image2_path, data.images2}}) {
      const cv::Mat image = ReadColorImage(path);
      if (image.cols != image_size || image.rows != image_size) {
        throw std::runtime_error(path + ": crop is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                 ", the network takes " + std::to_string(image_size) + "x" +
                                 std::to_string(image_size));
      }
      target[k].copy_(RgbTensorFromImage(image));
    }
    for (int c = 0; c < 4; ++c) data.cam2_from_cam1[k][c] = static_cast<float>(pair.cam2_from_cam1(c));
    const double views[4] = {pair.view1.yaw_deg, pair.view1.pitch_deg, pair.view2.yaw_deg, pair.view2.pitch_deg};
    for (int c = 0; c < 4; ++c) data.views_deg[k][c] = static_cast<float>(views[c]);
    data.overlap.push_back(pair.overlap);
  }
  return data;
}

PairDataset PairDataset::Subset(int64_t max_pairs) const {
  if (size() <= max_pairs) return *this;
  PairDataset subset;
  // Evenly spaced, so every overlap class of a class-sorted manifest stays represented.
  const torch::Tensor index = torch::linspace(0, size() - 1, max_pairs).round().to(torch::kLong);
  subset.images1 = images1.index_select(0, index);
  subset.images2 = images2.index_select(0, index);
  subset.cam2_from_cam1 = cam2_from_cam1.index_select(0, index);
  subset.views_deg = views_deg.index_select(0, index);
  for (int64_t k = 0; k < max_pairs; ++k) subset.overlap.push_back(overlap[index[k].item<int64_t>()]);
  return subset;
}

torch::Tensor PredictPairs(TrainableNetwork& network, const PairDataset& data, int batch_size) {
  torch::NoGradGuard no_grad;
  const bool was_training = network.Module().is_training();
  network.Module().eval();
  std::vector<torch::Tensor> outputs;
  for (int64_t start = 0; start < data.size(); start += batch_size) {
    const int64_t end = std::min(data.size(), start + batch_size);
    outputs.push_back(network.Predict(NormalizeForNetwork(data.images1.slice(0, start, end)),
                                      NormalizeForNetwork(data.images2.slice(0, start, end))));
  }
  network.Module().train(was_training);
  return outputs.empty() ? torch::empty({0, 4}) : torch::cat(outputs, 0);
}

std::vector<double> GeodesicErrorsDeg(const torch::Tensor& predicted, const torch::Tensor& ground_truth) {
  const std::vector<QuaternionWxyz> p = QuaternionsOfRows(predicted), g = QuaternionsOfRows(ground_truth);
  std::vector<double> errors;
  for (size_t k = 0; k < p.size(); ++k) errors.push_back(GeodesicErrorDeg(p[k], g[k]));
  return errors;
}

namespace {

// Opens the checkpoint folder's log and loads its last checkpoint; returns the step to continue from (0
// for a new run).
int64_t ResumeFromCheckpoint(TrainableNetwork& network, torch::optim::Adam& optimizer, const TrainingOptions& options,
                             std::ofstream* log_csv) {
  if (options.checkpoint_dir.empty()) return 0;
  const fs::path folder(options.checkpoint_dir);
  fs::create_directories(folder);
  const int64_t first_step = ReadCheckpointStep(folder);
  if (first_step > 0) {
    network.LoadCheckpoint((folder / "last.pt").string());
    torch::load(optimizer, (folder / "last.optimizer.pt").string());
    options.log("resumed from " + (folder / "last.pt").string() + " at step " + std::to_string(first_step));
  }
  const bool new_log = !fs::exists(folder / "log.csv");
  log_csv->open(folder / "log.csv", std::ios::app);
  if (new_log) {
    *log_csv << "step,train_loss,val_loss";
    for (const char* c : {"large", "small", "none"}) {
      *log_csv << ",val_median_" << c << "_deg,val_within10_" << c << "_percent,val_within30_" << c << "_percent";
    }
    *log_csv << ",ms_per_pair\n";
  }
  return first_step;
}

// Photometric changes of a uint8 batch (B, 3, S, S) -> float in [0, 1] (TrainingOptions::appearance_augmentation).
torch::Tensor AugmentAppearance(const torch::Tensor& images, torch::Generator& generator) {
  const int64_t batch = images.size(0);
  torch::Tensor x = images.to(torch::kFloat32).div(255.0);
  const auto uniform = [&](std::vector<int64_t> shape, double low, double high) {
    return torch::rand(shape, generator) * (high - low) + low;
  };
  x = x * torch::exp(uniform({batch, 1, 1, 1}, std::log(0.6), std::log(1.5)));
  x = x * uniform({batch, 3, 1, 1}, 0.85, 1.15);
  const torch::Tensor blur_kernel = torch::full({3, 1, 3, 3}, 1.0 / 9.0);
  const torch::Tensor blurred = torch::nn::functional::conv2d(torch::replication_pad2d(x, {1, 1, 1, 1}), blur_kernel,
                                                              torch::nn::functional::Conv2dFuncOptions().groups(3));
  x = torch::where(torch::rand({batch, 1, 1, 1}, generator) < 0.25, blurred, x);
  x = x + torch::randn(x.sizes(), generator) * uniform({batch, 1, 1, 1}, 0.0, 0.03);
  return x.clamp(0.0, 1.0).mul(255.0);
}

// The batch of a step: a slice of the epoch's permutation (a function of seed and epoch, so that a resumed
// run sees the batches an uninterrupted one would), each sample swapped and (with mirror_augmentation)
// mirrored with probability 1/2 each.
class BatchSampler {
 public:
  BatchSampler(const PairDataset& train, const TrainingOptions& options)
      : train_(train),
        options_(options),
        batch_(std::min<int64_t>(options.batch_size, train.size())),
        batches_per_epoch_(train.size() / batch_) {}

  int64_t batch_size() const { return batch_; }

  PairBatch Batch(int64_t step) {
    const int64_t epoch = step / batches_per_epoch_;
    if (epoch != order_epoch_) {
      torch::Generator generator = at::detail::createCPUGenerator(options_.seed * 1000003 + epoch);
      order_ = torch::randperm(train_.size(), generator, torch::kLong);
      order_epoch_ = epoch;
    }
    const int64_t first = (step % batches_per_epoch_) * batch_;
    const torch::Tensor index = order_.slice(0, first, first + batch_);
    PairBatch b{train_.images1.index_select(0, index), train_.images2.index_select(0, index),
                train_.cam2_from_cam1.index_select(0, index), train_.views_deg.index_select(0, index)};
    if (options_.appearance_augmentation) {
      torch::Generator generator = at::detail::createCPUGenerator(options_.seed * 104729 + step);
      b.images1 = AugmentAppearance(b.images1, generator);
      b.images2 = AugmentAppearance(b.images2, generator);
    }
    if (options_.swap_augmentation) {
      torch::Generator generator = at::detail::createCPUGenerator(options_.seed * 7919 + step);
      SwapPairs(torch::rand({batch_}, generator) < 0.5, b);
    }
    if (options_.mirror_augmentation) {
      torch::Generator generator = at::detail::createCPUGenerator(options_.seed * 15485863 + step);
      MirrorPairs(torch::rand({batch_}, generator) < 0.5, b);
    }
    return b;
  }

 private:
  const PairDataset& train_;
  const TrainingOptions& options_;
  const int64_t batch_, batches_per_epoch_;
  torch::Tensor order_;
  int64_t order_epoch_ = -1;
};

void SetLearningRate(torch::optim::Adam& optimizer, const TrainingOptions& options, int64_t step) {
  for (auto& group : optimizer.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(LearningRateAt(options, step));
  }
}

}  // namespace

double LearningRateAt(const TrainingOptions& options, int64_t step) {
  if (step < options.warmup_steps) return options.learning_rate * (step + 1) / options.warmup_steps;
  const double decay_start = std::max<double>(options.warmup_steps, options.decay_start_fraction * options.steps);
  const double decay_length = options.steps - 1 - decay_start;
  const double progress = decay_length > 0 ? std::clamp((step - decay_start) / decay_length, 0.0, 1.0) : 0.0;
  return options.learning_rate * (1.0 - progress * (1.0 - options.final_lr_fraction));
}

TrainingResult TrainNetwork(TrainableNetwork& network, const PairDataset& train, const PairDataset& val,
                            const TrainingOptions& options) {
  options.Check();
  if (train.size() == 0) throw std::invalid_argument("no training pairs");
  const Precision precision = PrecisionFromName(options.precision);
  if (options.channels_last) ToChannelsLast(network.Module());
  torch::optim::Adam optimizer(network.Module().parameters(),
                               torch::optim::AdamOptions(options.learning_rate).betas({0.9, 0.999}).eps(1e-10));
  TrainingResult result;
  std::ofstream log_csv;
  result.first_step = ResumeFromCheckpoint(network, optimizer, options, &log_csv);
  if (val.size() > 0 && result.first_step == 0) {
    // Where a new run starts (its init weights, or random): the first point of the learning curve.
    std::ofstream no_log;
    const double none = std::nan("");
    options.log(ValidationSummary(network, val, log_csv.is_open() ? log_csv : no_log, 0, none, none));
  }
  network.Module().train();
  BatchSampler sampler(train, options);
  double running_loss = 0.0, ms_per_pair = 0.0;
  int64_t running_count = 0;
  const auto start_time = std::chrono::steady_clock::now();
  for (int64_t step = result.first_step; step < options.steps; ++step) {
    const PairBatch batch = sampler.Batch(step);
    SetLearningRate(optimizer, options, step);
    optimizer.zero_grad();
    torch::Tensor loss;
    {
      const AutocastGuard autocast(precision);
      loss = network.Loss(InMemoryFormat(NormalizeForNetwork(batch.images1), options.channels_last),
                          InMemoryFormat(NormalizeForNetwork(batch.images2), options.channels_last),
                          batch.cam2_from_cam1, batch.views_deg);
    }
    loss.backward();
    optimizer.step();
    running_loss += loss.item<double>();
    ++running_count;
    result.steps_done = step + 1;
    const bool last = step + 1 == options.steps;
    if ((step + 1) % options.log_every == 0 || last) {
      result.last_train_loss = running_loss / running_count;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      ms_per_pair = 1000.0 * seconds / (step + 1 - result.first_step) / sampler.batch_size();
      std::ostringstream line;
      line << std::fixed << std::setprecision(4) << "step " << step + 1 << "/" << options.steps << " train loss "
           << result.last_train_loss << std::setprecision(1) << " (" << ms_per_pair << " ms/pair)";
      options.log(line.str());
      running_loss = 0.0;
      running_count = 0;
    }
    if (val.size() > 0 && ((step + 1) % options.validate_every == 0 || last)) {
      std::ofstream no_log;
      options.log(ValidationSummary(network, val, log_csv.is_open() ? log_csv : no_log, step + 1,
                                    result.last_train_loss, ms_per_pair));
    }
    if (!options.checkpoint_dir.empty() && ((step + 1) % options.checkpoint_every == 0 || last)) {
      SaveCheckpoint(network, optimizer, options.checkpoint_dir, step + 1, options.sidecar);
    }
  }
  return result;
}

TrainingResult TrainRotationNetwork(RotationNetwork& network, const PairDataset& train, const PairDataset& val,
                                    const TrainingOptions& options) {
  CascadedAttentionTrainee trainee(network);
  return TrainNetwork(trainee, train, val, options);
}

torch::Tensor PredictPairs(RotationNetwork& network, const PairDataset& data, int batch_size) {
  CascadedAttentionTrainee trainee(network);
  return PredictPairs(trainee, data, batch_size);
}

torch::Tensor CascadedAttentionTrainee::Loss(const torch::Tensor& images1, const torch::Tensor& images2,
                                             const torch::Tensor& cam2_from_cam1, const torch::Tensor& views_deg) {
  const torch::Tensor output = network_->ForwardOutput(
      images1, images2, none_pairs_train_matching_ ? torch::Tensor() : IsNoneOverlap(cam2_from_cam1));
  if (network_->config.UsesYawPitchBins()) return YawPitchBinsLoss(output, views_deg, bin_label_sigma_deg_);
  return SignInvariantQuaternionLoss(output, cam2_from_cam1);
}

torch::Tensor IsNoneOverlap(const torch::Tensor& cam2_from_cam1) {
  const std::vector<QuaternionWxyz> rotations = QuaternionsOfRows(cam2_from_cam1);
  torch::Tensor none = torch::zeros({static_cast<int64_t>(rotations.size())}, torch::kBool);
  for (int64_t k = 0; k < none.size(0); ++k) {
    const double angle_deg = RotationAngleDeg(RotationMatrixFromQuaternion(rotations[k].normalized()));
    none[k] = OverlapClassFromAngleDeg(angle_deg) == OverlapClass::kNone;
  }
  return none;
}

torch::Tensor CascadedAttentionTrainee::Predict(const torch::Tensor& images1, const torch::Tensor& images2) {
  return network_(images1, images2);
}

std::string CascadedAttentionTrainee::ValidationDiagnostics(const PairDataset& val) {
  std::vector<int64_t> large;
  for (int64_t k = 0; k < val.size() && large.size() < 100; ++k) {
    if (val.overlap[k] == OverlapClass::kLarge) large.push_back(k);
  }
  if (large.empty()) return "";
  const torch::Tensor index = torch::tensor(large, torch::kLong);
  PairDataset pairs;
  pairs.images1 = val.images1.index_select(0, index);
  pairs.images2 = val.images2.index_select(0, index);
  pairs.cam2_from_cam1 = val.cam2_from_cam1.index_select(0, index);
  const bool was_training = network_->is_training();
  const std::vector<AttentionCorrespondence> stages = MeasureAttentionCorrespondence(network_, pairs);
  network_->train(was_training);
  std::ostringstream text;
  text << std::fixed << std::setprecision(0) << " | Large pairs' attention at the true match (argmax / mass, chance "
       << 100.0 * stages.front().chance_fraction << " %):";
  for (const AttentionCorrespondence& stage : stages) {
    text << " " << stage.stage << " " << 100.0 * stage.hit_fraction << " / " << 100.0 * stage.mass_near << " %";
  }
  return text.str();
}

void CascadedAttentionTrainee::Save(const std::string& weights_path, const nlohmann::json& sidecar) {
  SaveRotationWeights(network_, weights_path, sidecar);
}

torch::Tensor DenseCorrVolTrainee::Loss(const torch::Tensor& images1, const torch::Tensor& images2,
                                        const torch::Tensor&, const torch::Tensor& views_deg) {
  return YawPitchBinsLoss(network_(images1, images2), views_deg, bin_label_sigma_deg_);
}

torch::Tensor DenseCorrVolTrainee::Predict(const torch::Tensor& images1, const torch::Tensor& images2) {
  return DecodeYawPitchBins(network_(images1, images2));
}

void DenseCorrVolTrainee::Save(const std::string& weights_path, const nlohmann::json& sidecar) {
  SaveDenseCorrVolWeights(network_, weights_path, sidecar);
}

void TrainingOptions::Check() const {
  CheckOptionPositive("steps", steps);
  CheckOptionPositive("batch_size", batch_size);
  CheckOptionPositive("learning_rate", learning_rate);
  CheckOptionInRange("final_lr_fraction", final_lr_fraction, 0.0, 1.0);
  CheckOptionNonNegative("warmup_steps", warmup_steps);
  CheckOptionInRange("decay_start_fraction", decay_start_fraction, 0.0, 1.0);
  PrecisionFromName(precision);
  CheckOptionPositive("checkpoint_every", checkpoint_every);
  CheckOptionPositive("validate_every", validate_every);
  CheckOptionPositive("log_every", log_every);
}

}  // namespace colmapx
