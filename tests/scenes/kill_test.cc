// kill -9 at random moments of the commands that write: rotation_prior_importer and rotation_prior_estimator
// (into the database) and model_bridger (an output folder). After every kill the database holds all or none
// of the run's priors and passes SQLite's integrity check, the output is absent or complete, the user's
// inputs are unchanged, and a rerun succeeds (nothing left behind trips it).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "tests/support/room_turn_workspace_fixture.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kKillsPerCommand = 20;

// Starts `command` (no shell left between us and it), kills it with SIGKILL after `delay` unless it ended.
// Returns whether it had ended by itself.
bool RunAndKillAfter(const std::string& command, std::chrono::milliseconds delay) {
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = Clock::now() + delay;
  int status = 0;
  while (Clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return false;
}

std::chrono::milliseconds TimeToComplete(const std::string& command) {
  const auto start = Clock::now();
  const testing::CommandResult run = testing::RunCommand(command);
  EXPECT_EQ(run.exit_code, 0) << command << "\n" << run.output;
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
}

std::string QueryText(const std::string& database, const std::string& sql) {
  sqlite3* handle = nullptr;
  EXPECT_EQ(sqlite3_open_v2(database.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(handle, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sql;
  std::string text;
  while (sqlite3_step(statement) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(statement); ++c) {
      const unsigned char* value = sqlite3_column_text(statement, c);
      text += (value ? reinterpret_cast<const char*>(value) : "NULL") +
              std::string(c + 1 < sqlite3_column_count(statement) ? "," : "\n");
    }
  }
  sqlite3_finalize(statement);
  sqlite3_close(handle);
  return text;
}

// The network's priors agree between runs to about 1e-6, not to the last digit: the estimator's table is
// compared by pair and source, the importer's in full.
// Every row of every table: COLMAP's own triangulator (which model_bridger runs) opens the database as stock
// COLMAP does and bumps the file header's change counter, so the bridger's input is compared by content.
std::string DatabaseContents(const std::string& database) {
  std::string contents;
  std::istringstream tables(QueryText(database, "SELECT name FROM sqlite_master WHERE type='table' ORDER BY name;"));
  for (std::string table; std::getline(tables, table);) {
    contents += table + "\n" + QueryText(database, "SELECT * FROM " + table + " ORDER BY rowid;");
  }
  return contents;
}

std::string PriorTable(const std::string& database, const std::string& columns = "qw, qx, qy, qz, sigma, source") {
  return QueryText(database, "SELECT pair_id, " + columns + " FROM rotation_priors ORDER BY pair_id;");
}

class KillNine : public testing::RoomTurnWorkspaceTest {
 protected:
  // Runs `command(-1)` to completion, then kills `command(k)` kKillsPerCommand times at uniform moments of
  // that run time, on a fresh copy of `pristine` each time, and calls `check(k, finished)` after each.
  void KillRepeatedly(const std::string& pristine, const std::function<std::string(int)>& command,
                      const std::function<void(int, bool)>& check) {
    fs::copy_file(pristine, database_, fs::copy_options::overwrite_existing);
    const std::chrono::milliseconds full = TimeToComplete(command(-1));
    complete_priors_ = PriorTable(database_, columns_);
    std::mt19937 random(13);
    std::uniform_int_distribution<long> moment(0, full.count());
    int killed = 0;
    for (int k = 0; k < kKillsPerCommand; ++k) {
      fs::copy_file(pristine, database_, fs::copy_options::overwrite_existing);
      const bool finished = RunAndKillAfter(command(k), std::chrono::milliseconds(moment(random)));
      killed += !finished;
      EXPECT_EQ(QueryText(database_, "PRAGMA integrity_check;"), "ok\n") << "kill " << k;
      check(k, finished);
    }
    // Run times vary with the load of the tests beside: some runs finish before their moment.
    EXPECT_GE(killed, kKillsPerCommand / 4) << "too few runs were killed";
  }

  std::string columns_ = "qw, qx, qy, qz, sigma, source";  // of PriorTable
  std::string complete_priors_;                            // the prior table after the uninterrupted run
};

TEST_F(KillNine, ImporterLeavesAllOrNoneOfItsPriors) {
  // Every pair of the scene's images: a transaction long enough to be killed inside.
  const fs::path priors = folder_ / "priors";
  fs::create_directories(priors);
  std::ofstream file(priors / "relative_poses.txt");
  std::vector<std::string> names;
  for (const colmap::image_t id : ground_truth_.RegImageIds()) names.push_back(ground_truth_.Image(id).Name());
  for (size_t i = 0; i < names.size(); ++i)
    for (size_t j = i + 1; j < names.size(); ++j) file << names[i] << " " << names[j] << " 1 0 0 0 0 0 0 2.0 test\n";
  file.close();
  const std::string pristine = (folder_ / "pristine.db").string();
  fs::copy_file(database_, pristine);
  const std::string before = PriorTable(pristine);
  const std::string import = testing::ColmapExtended() + " rotation_prior_importer --format glomap --database_path " +
                             database_ + " --input_path " + priors.string();
  KillRepeatedly(
      pristine, [&](int) { return import; },
      [&](int k, bool) {
        const std::string table = PriorTable(database_);
        EXPECT_TRUE(table == before || table == complete_priors_) << "kill " << k << ": part of the import was kept";
      });
  ASSERT_NE(complete_priors_, before);
  EXPECT_EQ(testing::RunCommand(import).exit_code, 0) << "a rerun after the last kill";
  EXPECT_EQ(PriorTable(database_), complete_priors_);
}

TEST_F(KillNine, EstimatorLeavesAllOrNoneOfItsPriors) {
  const std::string pristine = (folder_ / "pristine.db").string();
  fs::copy_file(database_, pristine);
  columns_ = "source";
  const std::string before = PriorTable(pristine, columns_);
  const std::string estimate = testing::ColmapExtended() + " rotation_prior_estimator --database_path " + database_ +
                               " --image_path " + (scene_ / "images").string() + " --input_path " +
                               SparseModels().string();
  KillRepeatedly(
      pristine, [&](int) { return estimate; },
      [&](int k, bool) {
        const std::string table = PriorTable(database_, columns_);
        EXPECT_TRUE(table == before || table == complete_priors_) << "kill " << k << ": part of the priors was kept";
      });
  ASSERT_NE(complete_priors_, before);
  EXPECT_EQ(testing::RunCommand(estimate).exit_code, 0) << "a rerun after the last kill";
  EXPECT_EQ(PriorTable(database_, columns_), complete_priors_);
}

TEST_F(KillNine, ModelBridgerLeavesNoOutputOrAWholeOne) {
  WriteBridgePriors();
  const std::string pristine = (folder_ / "pristine.db").string();
  fs::copy_file(database_, pristine);
  const auto models_before = testing::FolderDigests(SparseModels());
  const auto output = [&](int k) { return folder_ / ("bridged_" + std::to_string(k + 1)); };
  const auto bridge = [&](int k) {
    return testing::ColmapExtended() + " model_bridger --database_path " + database_ + " --image_path " +
           (scene_ / "images").string() + " --input_path " + SparseModels().string() + " --output_path " +
           output(k).string();
  };
  const std::string contents = DatabaseContents(pristine);
  KillRepeatedly(pristine, bridge, [&](int k, bool) {
    EXPECT_TRUE(DatabaseContents(database_) == contents) << "kill " << k << ": the database changed";
    if (fs::exists(output(k))) {
      colmap::Reconstruction bridged;
      bridged.Read(output(k).string());  // complete: all three files of a whole model
      EXPECT_EQ(bridged.NumRegImages(), ground_truth_.NumRegImages()) << "kill " << k;
      EXPECT_TRUE(fs::exists(output(k) / "bridges.json")) << "kill " << k;
    }
  });
  EXPECT_EQ(testing::FolderDigests(SparseModels()), models_before);
  const testing::CommandResult rerun = testing::RunCommand(bridge(kKillsPerCommand - 1));
  EXPECT_EQ(rerun.exit_code, 0) << "a rerun into the last killed output\n" << rerun.output;
  EXPECT_TRUE(
      testing::EntriesStartingWith(folder_, output(kKillsPerCommand - 1).filename().string() + ".partial-").empty())
      << "the rerun removes what killed runs left beside its output";
}

}  // namespace
}  // namespace colmapx
