// rotation_prior_exporter and rotation_prior_importer through the colmap-extended binary.
#include <gtest/gtest.h>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "tests/support/synthetic_view_graph.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::RunCommand;

using testing::MakeDatabaseWithImages;

class RotationPriorIo : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = testing::ScratchFolder(std::string("RotationPriorIo_") +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    source_ = (folder_ / "source.db").string();
    MakeDatabaseWithImages(source_, {"a.png", "b.png", "c.png", "d.png"});
    std::mt19937 rng(8);
    colmap::Database database(source_);
    for (const auto& [id1, id2] : std::vector<std::pair<int, int>>{{1, 2}, {3, 1}, {2, 4}}) {
      colmap::RotationPrior prior;
      prior.qvec = QuaternionFromRotationMatrix(testing::RandomRotation(&rng));
      prior.sigma = 0.01 * (id1 + id2);
      prior.source = "net:w" + std::to_string(id1);
      database.WriteRotationPrior(id1, id2, prior);
    }
  }

  std::filesystem::path folder_;
  std::string source_;
};

TEST_F(RotationPriorIo, EveryFormatRoundTripsIntoADatabaseWithOtherIds) {
  for (const std::string format : {"glomap", "1dsfm", "g2o", "json"}) {
    const std::string exported = (folder_ / ("export_" + format)).string();
    auto run = RunCommand(testing::ColmapExtended() + " rotation_prior_exporter --database_path " + source_ +
                          " --output_path " + exported + " --format " + format);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string target = (folder_ / ("target_" + format + ".db")).string();
    MakeDatabaseWithImages(target, {"d.png", "c.png", "b.png", "a.png"});  // same names, other ids
    run = RunCommand(testing::ColmapExtended() + " rotation_prior_importer --database_path " + target +
                     " --input_path " + exported + " --format " + format);
    ASSERT_EQ(run.exit_code, 0) << run.output;

    colmap::Database from(source_), to(target);
    EXPECT_EQ(to.NumRotationPriors(), 3u) << format;
    for (const auto& [name1, name2] :
         std::vector<std::pair<std::string, std::string>>{{"a.png", "b.png"}, {"c.png", "a.png"}, {"b.png", "d.png"}}) {
      const colmap::RotationPrior original =
          from.ReadRotationPrior(from.ReadImageWithName(name1).ImageId(), from.ReadImageWithName(name2).ImageId());
      const colmap::RotationPrior imported =
          to.ReadRotationPrior(to.ReadImageWithName(name1).ImageId(), to.ReadImageWithName(name2).ImageId());
      EXPECT_LT(SignInvariantQuaternionDistance(original.qvec, imported.qvec), 1e-9) << format << " " << name1;
      if (format != "1dsfm") {
        EXPECT_NEAR(original.sigma, imported.sigma, 1e-9) << format;
      }
      if (format == "glomap" || format == "json") {
        EXPECT_EQ(original.source, imported.source);
      }
    }
  }
}

TEST_F(RotationPriorIo, UnknownImageFailsAndWritesNothing) {
  const std::string exported = (folder_ / "export").string();
  ASSERT_EQ(RunCommand(testing::ColmapExtended() + " rotation_prior_exporter --database_path " + source_ +
                       " --output_path " + exported)
                .exit_code,
            0);
  const std::string target = (folder_ / "target.db").string();
  MakeDatabaseWithImages(target, {"a.png", "b.png", "c.png"});  // no d.png
  const auto run = RunCommand(testing::ColmapExtended() + " rotation_prior_importer --database_path " + target +
                              " --input_path " + exported);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("image d.png is not in " + target), std::string::npos) << run.output;
  EXPECT_EQ(colmap::Database(target).NumRotationPriors(), 0u);
}

TEST_F(RotationPriorIo, MissingDatabaseAndUnknownFormatFail) {
  const std::string missing = (folder_ / "missing.db").string();
  auto run = RunCommand(testing::ColmapExtended() + " rotation_prior_exporter --database_path " + missing +
                        " --output_path " + (folder_ / "out").string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find(missing + ": database does not exist"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(missing));
  run = RunCommand(testing::ColmapExtended() + " rotation_prior_exporter --database_path " + source_ +
                   " --output_path " + (folder_ / "out").string() + " --format bal");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("unknown prior format 'bal'"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(folder_ / "out"));
}

}  // namespace
}  // namespace colmapx
