// The colmap-extended binary's command table: stock commands and every plugin command.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::RunCommand;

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
        "prior_pair_selector", "rotation_averager", "rotation_estimator", "rotation_model_evaluator",
        "rotation_model_trainer", "rotation_prior_estimator", "rotation_prior_exporter", "rotation_prior_importer",
        "view_graph_analyzer"}) {
    EXPECT_NE(run.output.find(std::string("\n  ") + plugin + "\n"), std::string::npos) << plugin;
  }
  const auto unknown = RunCommand(testing::ColmapExtended() + " no_such_command");
  EXPECT_NE(unknown.exit_code, 0);
}

}  // namespace
}  // namespace colmapx
