// The colmap-extended binary's command table: stock commands and every plugin command, the network commands
// run by colmap-extended-networks beside it.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::RunCommand;

std::string NetworksExecutable() {
  return (std::filesystem::path(testing::ColmapExtended()).parent_path() / "colmap-extended-networks").string();
}

TEST(ColmapExtendedBinary, HelpListsStockAndPluginCommands) {
  const auto run = RunCommand(testing::ColmapExtended() + " help");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto stock = RunCommand(testing::DebianColmap() + " help");
  ASSERT_EQ(stock.exit_code, 0) << stock.output;
  // Every command the stock Debian colmap lists is listed by ours too.
  std::istringstream lines(stock.output.substr(stock.output.find("Available commands:")));
  std::string line;
  std::getline(lines, line);
  int num_stock = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("  ", 0) != 0) continue;
    ++num_stock;
    EXPECT_NE(run.output.find("\n" + line + "\n"), std::string::npos) << "missing stock command" << line;
  }
  EXPECT_GT(num_stock, 40);
  for (const char* plugin :
       {"attention_map_renderer", "bridged_reconstructor", "model_bridger", "panorama_pair_generator",
        "prior_pair_selector", "rotation_averager", "rotation_estimator", "rotation_model_averager",
        "rotation_model_evaluator", "rotation_model_trainer", "rotation_prior_estimator", "rotation_prior_exporter",
        "rotation_prior_importer", "view_graph_analyzer"}) {
    EXPECT_NE(run.output.find(std::string("\n  ") + plugin + "\n"), std::string::npos) << plugin;
  }
  const auto unknown = RunCommand(testing::ColmapExtended() + " no_such_command");
  EXPECT_NE(unknown.exit_code, 0);
  const auto networks = RunCommand(NetworksExecutable() + " help");
  ASSERT_EQ(networks.exit_code, 0) << networks.output;
  EXPECT_EQ(networks.output, run.output);
}

TEST(ColmapExtendedBinary, OnlyTheNetworksExecutableLoadsLibTorch) {
  const auto lean = RunCommand("ldd " + testing::ColmapExtended());
  ASSERT_EQ(lean.exit_code, 0) << lean.output;
  EXPECT_EQ(lean.output.find("libtorch"), std::string::npos) << lean.output;
  EXPECT_NE(lean.output.find("libglog"), std::string::npos) << lean.output;
  const auto networks = RunCommand("ldd " + NetworksExecutable());
  ASSERT_EQ(networks.exit_code, 0) << networks.output;
  EXPECT_NE(networks.output.find("libtorch_cpu"), std::string::npos) << networks.output;
}

TEST(ColmapExtendedBinary, NetworkCommandsRunInTheNetworksExecutableWithTheSameArguments) {
  const std::filesystem::path folder = testing::ScratchFolder("NetworkCommandForwarding");
  const std::string missing = (folder / "missing.png").string();
  const std::string arguments = " rotation_estimator --image_path1 " + missing + " --image_path2 " + missing;
  const auto forwarded = RunCommand(testing::ColmapExtended() + arguments);
  const auto direct = RunCommand(NetworksExecutable() + arguments);
  EXPECT_NE(direct.exit_code, 0);
  EXPECT_EQ(forwarded.exit_code, direct.exit_code);
  EXPECT_EQ(forwarded.output, direct.output);
  EXPECT_NE(forwarded.output.find(missing), std::string::npos) << forwarded.output;
  // Options are the networks executable's too: its help, not the forwarder's.
  const auto help = RunCommand(testing::ColmapExtended() + " rotation_estimator --help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_NE(help.output.find("--focal_length1"), std::string::npos) << help.output;
}

TEST(ColmapExtendedBinary, ANetworkCommandWithoutTheNetworksExecutableFailsAndSaysWhere) {
  const std::filesystem::path folder = testing::ScratchFolder("NetworksExecutableMissing");
  const std::filesystem::path copy = folder / "colmap-extended";
  std::filesystem::copy_file(testing::ColmapExtended(), copy);
  const auto run = RunCommand(copy.string() + " rotation_estimator --image_path1 a.png --image_path2 b.png");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find((folder / "colmap-extended-networks").string()), std::string::npos) << run.output;
  // The commands without a network run without it.
  EXPECT_EQ(RunCommand(copy.string() + " view_graph_analyzer --help").exit_code, 0);
}

}  // namespace
}  // namespace colmapx
