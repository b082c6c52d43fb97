#include "model/pair_manifest.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace colmapx {
namespace {

constexpr const char* kHeader =
    "pair_id,panorama_id,panorama_id2,image1,image2,yaw1_deg,pitch1_deg,yaw2_deg,pitch2_deg,qw,qx,qy,qz,overlap";
constexpr int kColumns = 14;

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

OverlapClass OverlapClassFromName(const std::string& name) {
  for (const OverlapClass c : {OverlapClass::kLarge, OverlapClass::kSmall, OverlapClass::kNone}) {
    if (name == OverlapClassName(c)) return c;
  }
  throw std::invalid_argument("unknown overlap class '" + name + "' (Large, Small or None)");
}

std::vector<PairRecord> ReadPairManifest(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot read the pair manifest");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::vector<PairRecord> pairs;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what);
    };
    if (!header_seen) {
      if (line != kHeader) fail("expected the header '" + std::string(kHeader) + "'");
      header_seen = true;
      continue;
    }
    const std::vector<std::string> f = SplitCsvLine(line);
    if (static_cast<int>(f.size()) != kColumns) fail("expected " + std::to_string(kColumns) + " columns");
    PairRecord pair;
    pair.pair_id = f[0];
    pair.panorama_id = f[1];
    pair.panorama_id2 = f[2];
    pair.image1 = f[3];
    pair.image2 = f[4];
    pair.image1_path = (folder / f[3]).string();
    pair.image2_path = (folder / f[4]).string();
    try {
      pair.view1 = {std::stod(f[5]), std::stod(f[6])};
      pair.view2 = {std::stod(f[7]), std::stod(f[8])};
      pair.cam2_from_cam1 = QuaternionWxyz(std::stod(f[9]), std::stod(f[10]), std::stod(f[11]), std::stod(f[12]));
      pair.overlap = OverlapClassFromName(f[13]);
    } catch (const std::exception& error) {
      fail(std::string("malformed value: ") + error.what());
    }
    if (!pair.cam2_from_cam1.allFinite() || std::abs(pair.cam2_from_cam1.norm() - 1.0) > 1e-5) {
      fail("the quaternion is not a unit quaternion");
    }
    const double angle = RotationAngleDeg(RotationMatrixFromQuaternion(pair.cam2_from_cam1));
    if (OverlapClassFromAngleDeg(angle) != pair.overlap && std::abs(angle - 45.0) > 1e-3 &&
        std::abs(angle - 90.0) > 1e-3) {
      fail("overlap class " + f[13] + " disagrees with the rotation angle " + std::to_string(angle) + " deg");
    }
    pairs.push_back(std::move(pair));
  }
  if (!header_seen) throw std::runtime_error(path + ": empty pair manifest (no header)");
  return pairs;
}

std::string PairManifestText(const std::vector<PairRecord>& pairs, const std::vector<std::string>& comment) {
  std::ostringstream out;
  for (const std::string& line : comment) out << "# " << line << "\n";
  out << kHeader << "\n" << std::setprecision(10);
  for (const PairRecord& p : pairs) {
    const QuaternionWxyz& q = p.cam2_from_cam1;
    out << p.pair_id << "," << p.panorama_id << "," << p.panorama_id2 << "," << p.image1 << "," << p.image2 << ","
        << p.view1.yaw_deg << "," << p.view1.pitch_deg << "," << p.view2.yaw_deg << "," << p.view2.pitch_deg << ","
        << q(0) << "," << q(1) << "," << q(2) << "," << q(3) << "," << OverlapClassName(p.overlap) << "\n";
  }
  return out.str();
}

}  // namespace colmapx
