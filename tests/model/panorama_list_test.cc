// The panorama lists a pair generator reads: the CSV's columns and split, errors by file and line, and the
// sources of the rotation-only and the -T (two viewpoints) variants.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "model/panorama_list.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

TEST(PanoramaList, CsvColumnsSplitAndViewpointSources) {
  const fs::path folder = testing::ScratchFolder("panorama_list");
  const std::string path = (folder / "panoramas.csv").string();
  std::ofstream(path) << "file,panorama_id,scene_id,kind,view,split\r\n"
                      << "a0.png,a0,a,room,0,train\r\nb1.png,b1,b,room,1,val\r\na1.png,a1,a,room,1,train\r\n";
  const std::vector<PanoramaEntry> entries = ReadPanoramaCsv(path);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].path, (folder / "a0.png").string());
  EXPECT_EQ(entries[1].Split(), "val");
  EXPECT_EQ(entries[2].view, 1);

  const auto crops = PanoramaPairSources(entries, "train", false);
  ASSERT_EQ(crops.size(), 2u);  // each train panorama with itself
  EXPECT_EQ(crops[0].first.id, crops[0].second.id);
  const auto translated = PanoramaPairSources(entries, "all", true);
  ASSERT_EQ(translated.size(), 1u);  // scene a: viewpoint 0 with viewpoint 1; scene b has one viewpoint
  EXPECT_EQ(translated[0].first.id, "a0");
  EXPECT_EQ(translated[0].second.id, "a1");
  EXPECT_DOUBLE_EQ(DefaultMaxPitchDeg("room"), 30.0);
  EXPECT_DOUBLE_EQ(DefaultMaxPitchDeg("outdoor"), 45.0);
}

TEST(PanoramaList, MalformedListsNameTheFileAndLine) {
  const fs::path folder = testing::ScratchFolder("panorama_list_bad");
  const std::string path = (folder / "panoramas.csv").string();
  std::ofstream(path) << "file,panorama_id,scene_id,kind,view\na.png,a,a,room,5x\n";
  testing::ExpectErrorMentions([&] { ReadPanoramaCsv(path); }, {"panoramas.csv:2", "view '5x'"});
  std::ofstream(path) << "file,panorama_id,scene_id,kind,view,split\na.png,a,a,room,0,holdout\n";
  testing::ExpectErrorMentions([&] { ReadPanoramaCsv(path); }, {"panoramas.csv:2", "holdout"});
  std::ofstream(path) << "file,panorama_id,kind,view\na.png,a,room,0\n";
  testing::ExpectErrorMentions([&] { ReadPanoramaCsv(path); }, {"panoramas.csv", "scene_id"});
}

}  // namespace
}  // namespace colmapx
