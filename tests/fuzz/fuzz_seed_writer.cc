// Writes the seed corpus of every fuzz target into OUTPUT/<target>/: files written by the project's own
// writers (prior formats, pair manifest), and small valid pair and panorama lists.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/units.h"
#include "model/pair_manifest.h"
#include "priors/prior_formats.h"

namespace fs = std::filesystem;

namespace {

void WriteSeed(const fs::path& folder, const std::string& name, const std::string& contents) {
  fs::create_directories(folder);
  std::ofstream(folder / name, std::ios::binary) << contents;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seed_writer OUTPUT" << std::endl;
    return 1;
  }
  const fs::path output(argv[1]);
  std::vector<colmapx::NamedRotationPrior> priors(3);
  const char* names[] = {"a.png", "b2.png", "c.jpg"};
  for (int k = 0; k < 3; ++k) {
    priors[k].image_name1 = names[k];
    priors[k].image_name2 = names[(k + 1) % 3];
    priors[k].cam2_from_cam1 = Eigen::Vector4d(1.0, 0.1 * k, -0.2, 0.05).normalized();
    priors[k].sigma_rad = k == 2 ? std::numeric_limits<double>::quiet_NaN() : 0.01 * (k + 1);
    priors[k].source = "seed";
  }
  for (const std::string format : {"glomap", "1dsfm", "g2o", "json"}) {
    std::string joined;
    for (const auto& [name, contents] :
         colmapx::WritePriorFiles(colmapx::PriorFormatFromName(format), priors, colmapx::DegToRad(15.0))) {
      if (!joined.empty()) joined += '\0';
      joined += contents;
    }
    WriteSeed(output / ("fuzz_prior_" + format), "written", joined);
  }
  std::vector<colmapx::PairRecord> records(2);
  records[0].pair_id = "p0";
  records[0].panorama_id = records[0].panorama_id2 = "pano";
  records[0].image1 = "images/p0_1.png";
  records[0].image2 = "images/p0_2.png";
  records[1] = records[0];
  records[1].pair_id = "p1";
  records[1].view2.yaw_deg = 120.0;
  records[1].cam2_from_cam1 = Eigen::Vector4d(0.5, 0.0, 0.8660254037844386, 0.0);
  records[1].overlap = colmapx::OverlapClass::kNone;
  WriteSeed(output / "fuzz_pair_manifest", "written", colmapx::PairManifestText(records, {"seed"}));
  WriteSeed(output / "fuzz_image_pair_list", "pairs", "a.png b.png\n# comment\nc.jpg a.png\n\nb.png c.jpg\n");
  WriteSeed(output / "fuzz_panorama_csv", "panoramas",
            "file,panorama_id,scene_id,kind,view,split\r\na.png,a,s1,room,0,train\nb.png,b,s1,room,1,val\n");
  return 0;
}
