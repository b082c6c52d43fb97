// Benchmark: the plugin's stages on a synthetic workspace (tests/support/synthetic_workspace.h) against the
// stock mapper on the same database, in one run. Each stage is the colmap-extended command a user runs, in
// its own process: wall time and the process's peak resident memory. Prints a Markdown table. The network's
// priors across the walls of dots must not convince the bridger (no pair across two walks was matched, so
// nothing checks the overlap they claim), so model_bridger runs a second time on a copy of the database
// whose priors on the same pairs are the ground truth (sigma 2 deg): every bridge is made and the whole model
// triangulated and adjusted, the bridger's most expensive case. Each bridged model is checked against the
// truth (images, worst rotation error).
//   bench_workspace_stages [NUM_IMAGES [NUM_WALKS]]     (default: 1000 5)
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/synthetic_workspace.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

struct StageRun {
  std::string name;
  double seconds = 0.0;
  double peak_mb = 0.0;
};

// Runs the command with its output in `log`; throws when it fails, naming the log.
StageRun Run(const std::string& name, const std::vector<std::string>& arguments, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid) throw std::runtime_error(name + ": cannot be started");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(name + " failed; see " + log.string());
  }
  return {name, seconds, usage.ru_maxrss / 1024.0};
}

// The bridged model's images and its worst rotation error against the truth.
std::string BridgedModelAgainstTruth(const fs::path& model, const colmapx::testing::SyntheticWorkspace& workspace) {
  colmap::Reconstruction reconstruction;
  reconstruction.Read(model.string());
  std::ostringstream out;
  out << reconstruction.NumRegImages() << " images, worst rotation error "
      << colmapx::testing::WorstRotationErrorDeg(reconstruction, workspace) << " deg";
  return out.str();
}

int CountModels(const fs::path& sparse) {
  int models = 0;
  for (const auto& entry : fs::directory_iterator(sparse)) models += fs::exists(entry.path() / "images.bin");
  return models;
}

// A copy of the database with the true rotation on every pair of `pairs_file` as its only priors.
void WriteTruePriors(const colmapx::testing::SyntheticWorkspace& workspace, const fs::path& pairs_file,
                     const fs::path& database_copy) {
  fs::copy_file(workspace.database, database_copy, fs::copy_options::overwrite_existing);
  colmap::Database database(database_copy.string());
  colmap::DatabaseTransaction transaction(&database);
  database.ClearRotationPriors();
  std::map<std::string, colmapx::ImageId> id_of_name;
  for (const colmap::Image& image : database.ReadAllImages()) id_of_name[image.Name()] = image.ImageId();
  for (const std::string& line : colmapx::testing::ReadDataLines(pairs_file)) {
    std::istringstream fields(line);
    std::string name1, name2;
    fields >> name1 >> name2;
    const colmapx::ImageId id1 = id_of_name.at(name1), id2 = id_of_name.at(name2);
    colmap::RotationPrior prior;
    prior.qvec = colmapx::QuaternionFromRotationMatrix(
        colmapx::RelativeRotation(workspace.cam_from_world.at(id1), workspace.cam_from_world.at(id2)));
    prior.sigma = colmapx::DegToRad(2.0);
    prior.source = "ground_truth";
    database.WriteRotationPrior(id1, id2, prior);
  }
}

}  // namespace

int main(int argc, char** argv) {
  colmapx::testing::SyntheticWorkspaceOptions options;
  if (argc > 1) options.num_images = std::stoi(argv[1]);
  if (argc > 2) options.num_walks = std::stoi(argv[2]);
  const fs::path root = colmapx::testing::ScratchFolder("bench_workspace_stages");
  const auto made_at = std::chrono::steady_clock::now();
  const colmapx::testing::SyntheticWorkspace workspace = MakeSyntheticWorkspace(root / "workspace", options);
  const double make_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - made_at).count();
  const std::string x = colmapx::testing::ColmapExtended();
  const std::string database = workspace.database.string(), images = workspace.images.string();
  const fs::path sparse = root / "sparse", logs = root / "logs";
  fs::create_directories(sparse);
  fs::create_directories(logs);
  auto log = [&](const std::string& stage) { return logs / (stage + ".log"); };

  const StageRun mapper =
      Run("mapper (stock)", {x, "mapper", "--database_path", database, "--image_path", images, "--output_path", sparse},
          log("mapper"));
  const int num_models = CountModels(sparse);
  const std::vector<StageRun> stages = {
      Run("view_graph_analyzer",
          {x, "view_graph_analyzer", "--database_path", database, "--input_path", sparse, "--output_path",
           (root / "report.json").string()},
          log("view_graph_analyzer")),
      Run("prior_pair_selector",
          {x, "prior_pair_selector", "--database_path", database, "--input_path", sparse, "--output_path",
           (root / "pairs.txt").string()},
          log("prior_pair_selector")),
      Run("rotation_prior_estimator",
          {x, "rotation_prior_estimator", "--database_path", database, "--image_path", images, "--input_path", sparse,
           "--pairs_path", (root / "pairs.txt").string()},
          log("rotation_prior_estimator")),
      Run("rotation_averager",
          {x, "rotation_averager", "--database_path", database, "--input_path", sparse, "--output_path",
           (root / "averaged").string()},
          log("rotation_averager")),
      Run("model_bridger",
          {x, "model_bridger", "--database_path", database, "--image_path", images, "--input_path", sparse,
           "--output_path", (root / "bridged").string()},
          log("model_bridger")),
  };
  const fs::path true_priors = root / "true_priors.db";
  WriteTruePriors(workspace, root / "pairs.txt", true_priors);
  const StageRun bridged =
      Run("model_bridger, true priors (every bridge made)",
          {x, "model_bridger", "--database_path", true_priors.string(), "--image_path", images, "--input_path",
           sparse, "--output_path", (root / "bridged_true_priors").string()},
          log("model_bridger_true_priors"));

  std::printf("\n%d images in %d walks, %d wall points, %d verified pairs (mean %.0f inliers); made in %.1f s; "
              "the stock mapper left %d models. Logs: %s\n\n",
              options.num_images, options.num_walks, workspace.num_points, workspace.num_verified_pairs,
              workspace.mean_inliers, make_seconds, num_models, logs.c_str());
  std::printf("| stage | wall s | peak MB | share of the stock mapper's time |\n|---|---:|---:|---:|\n");
  std::printf("| %s | %.2f | %.0f | 100 %% |\n", mapper.name.c_str(), mapper.seconds, mapper.peak_mb);
  double total = 0.0, peak = 0.0;
  for (const StageRun& stage : stages) {
    std::printf("| %s | %.2f | %.0f | %.1f %% |\n", stage.name.c_str(), stage.seconds, stage.peak_mb,
                100.0 * stage.seconds / mapper.seconds);
    total += stage.seconds;
    peak = std::max(peak, stage.peak_mb);
  }
  std::printf("| **our stages, total** | **%.2f** | %.0f (largest) | **%.1f %%** |\n", total, peak,
              100.0 * total / mapper.seconds);
  const double total_bridged = total - stages.back().seconds + bridged.seconds;
  std::printf("| %s | %.2f | %.0f | %.1f %% |\n", bridged.name.c_str(), bridged.seconds, bridged.peak_mb,
              100.0 * bridged.seconds / mapper.seconds);
  std::printf("| **our stages, total, with it** | **%.2f** | %.0f (largest) | **%.1f %%** |\n", total_bridged,
              std::max(peak, bridged.peak_mb), 100.0 * total_bridged / mapper.seconds);
  std::printf("\nBridged model, network priors: %s. With the true priors: %s.\n",
              BridgedModelAgainstTruth(root / "bridged", workspace).c_str(),
              BridgedModelAgainstTruth(root / "bridged_true_priors", workspace).c_str());
  return 0;
}
