#include "priors/prior_formats.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "priors/prior_validation.h"

namespace colmapx {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kG2oTranslationInformation = 1e-6;  // rotation-only priors: almost no translation weight

const char* const kGlomapFile = "relative_poses.txt";
const char* const kOneDsfmEdges = "EGs.txt";
const char* const kOneDsfmList = "list.txt";
const char* const kG2oFile = "priors.g2o";
const char* const kG2oNames = "names.txt";
const char* const kJsonFile = "rotation_priors.json";

// Bundler camera axes (x right, y up, z backwards) from COLMAP's (x right, y down, z forward).
const Eigen::Matrix3d kBundlerFromColmap = Eigen::Vector3d(1, -1, -1).asDiagonal();

// The text formats separate fields by whitespace; JSON holds any name.
void CheckName(const std::string& name, PriorFormat format) {
  if (name.empty()) throw std::invalid_argument("an image name is empty");
  if (format != PriorFormat::kJson && name.find_first_of(" \t\r\n") != std::string::npos) {
    throw std::invalid_argument("image name '" + name +
                                "' has whitespace, which this format cannot hold; export as json");
  }
}

// Image names in first-seen order, for the index-based formats.
std::vector<std::string> IndexNames(const std::vector<NamedRotationPrior>& priors,
                                    std::unordered_map<std::string, int>* index_of) {
  std::vector<std::string> names;
  for (const NamedRotationPrior& prior : priors) {
    for (const std::string* name : {&prior.image_name1, &prior.image_name2}) {
      if (index_of->emplace(*name, static_cast<int>(names.size())).second) names.push_back(*name);
    }
  }
  return names;
}

std::string NamesFile(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += name + "\n";
  return text;
}

std::vector<std::string> ReadNames(const std::string& text) {
  std::vector<std::string> names;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name;
    fields >> name;  // Bundler's list.txt may carry "0 focal" after the name
    if (!name.empty()) names.push_back(name);
  }
  return names;
}

// Reads one whitespace-separated number; unlike operator>>, accepts "nan" and "inf", so that non-finite
// values are reported as such.
struct Number {
  double* value;
};
std::istream& operator>>(std::istream& in, Number&& number) {
  std::string token;
  if (!(in >> token)) return in;
  try {
    size_t used = 0;
    *number.value = std::stod(token, &used);
    if (used != token.size()) in.setstate(std::ios::failbit);
  } catch (const std::exception&) {
    in.setstate(std::ios::failbit);
  }
  return in;
}

[[noreturn]] void Malformed(const std::string& file, int line_number, const std::string& what) {
  throw std::runtime_error(file + ":" + std::to_string(line_number) + ": " + what);
}

const std::string& NameAt(const std::vector<std::string>& names, long index, const std::string& file, int line) {
  if (index < 0 || index >= static_cast<long>(names.size())) {
    Malformed(file, line, "image index " + std::to_string(index) + " is not in the name list");
  }
  return names[index];
}

// Lines that are neither empty nor comments, with their numbers.
template <typename Handle>
void ForEachDataLine(const std::string& text, Handle handle) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    handle(line, number);
  }
}

// prior_validation.h's rules, reported at the file and line.
void Validate(NamedRotationPrior* prior, const std::string& file, int line) {
  try {
    prior->cam2_from_cam1 = ValidPriorQuaternion(prior->cam2_from_cam1);
    prior->sigma_rad = ValidPriorSigmaRad(prior->sigma_rad);
  } catch (const std::invalid_argument& error) {
    Malformed(file, line, error.what());
  }
}

// A pair given twice (in either order) is ambiguous: which one holds?
void RejectDuplicatePairs(const std::vector<NamedRotationPrior>& priors, const std::string& file) {
  std::map<std::pair<std::string, std::string>, size_t> seen;
  for (size_t k = 0; k < priors.size(); ++k) {
    const std::pair<std::string, std::string> key = std::minmax(priors[k].image_name1, priors[k].image_name2);
    const auto [it, inserted] = seen.emplace(key, k);
    if (!inserted) {
      throw std::runtime_error(file + ": the pair " + key.first + " " + key.second + " has two priors (entries " +
                               std::to_string(it->second + 1) + " and " + std::to_string(k + 1) + ")");
    }
  }
}

PriorFiles WriteGlomap(const std::vector<NamedRotationPrior>& priors) {
  std::ostringstream out;
  out << "# Relative rotation priors, cam2_from_cam1 (x2 = R x1 + t); t = 0: rotation only\n"
         "# IMAGE_NAME_1 IMAGE_NAME_2 QW QX QY QZ TX TY TZ SIGMA_DEG SOURCE\n"
      << std::setprecision(17);
  for (const NamedRotationPrior& prior : priors) {
    const QuaternionWxyz& q = prior.cam2_from_cam1;
    out << prior.image_name1 << " " << prior.image_name2 << " " << q(0) << " " << q(1) << " " << q(2) << " " << q(3)
        << " 0 0 0 " << RadToDeg(prior.sigma_rad) << " " << (prior.source.empty() ? "-" : prior.source) << "\n";
  }
  return {{kGlomapFile, out.str()}};
}

std::vector<NamedRotationPrior> ReadGlomap(const std::function<std::string(const std::string&)>& read_file) {
  std::vector<NamedRotationPrior> priors;
  ForEachDataLine(read_file(kGlomapFile), [&](const std::string& line, int number) {
    std::istringstream fields(line);
    NamedRotationPrior prior;
    double t[3];
    std::string sigma_deg;
    fields >> prior.image_name1 >> prior.image_name2;
    for (int k = 0; k < 4; ++k) fields >> Number{&prior.cam2_from_cam1(k)};
    for (double& value : t) fields >> Number{&value};
    if (!fields) Malformed(kGlomapFile, number, "expected NAME1 NAME2 QW QX QY QZ TX TY TZ");
    // Our two extra columns are optional: plain GLOMAP files have none.
    prior.sigma_rad = kNaN;
    if (fields >> sigma_deg) {
      std::istringstream sigma_field(sigma_deg);
      double value;
      if (!(sigma_field >> Number{&value})) Malformed(kGlomapFile, number, "sigma '" + sigma_deg + "' is not a number");
      prior.sigma_rad = DegToRad(value);
    }
    if (!(fields >> prior.source) || prior.source == "-") prior.source.clear();
    prior.score = kNaN;
    Validate(&prior, kGlomapFile, number);
    priors.push_back(prior);
  });
  return priors;
}

PriorFiles WriteOneDsfm(const std::vector<NamedRotationPrior>& priors) {
  std::unordered_map<std::string, int> index_of;
  const std::vector<std::string> names = IndexNames(priors, &index_of);
  std::ostringstream out;
  out << std::setprecision(17);
  for (const NamedRotationPrior& prior : priors) {
    const Eigen::Matrix3d R = RotationMatrixFromQuaternion(prior.cam2_from_cam1);
    const Eigen::Matrix3d R_ij = kBundlerFromColmap * R.transpose() * kBundlerFromColmap;
    out << index_of.at(prior.image_name1) << " " << index_of.at(prior.image_name2);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out << " " << R_ij(r, c);
    out << " 0 0 0\n";
  }
  return {{kOneDsfmEdges, out.str()}, {kOneDsfmList, NamesFile(names)}};
}

std::vector<NamedRotationPrior> ReadOneDsfm(const std::function<std::string(const std::string&)>& read_file) {
  const std::vector<std::string> names = ReadNames(read_file(kOneDsfmList));
  std::vector<NamedRotationPrior> priors;
  ForEachDataLine(read_file(kOneDsfmEdges), [&](const std::string& line, int number) {
    std::istringstream fields(line);
    long i, j;
    Eigen::Matrix3d R_ij;
    fields >> i >> j;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) fields >> Number{&R_ij(r, c)};
    if (!fields) Malformed(kOneDsfmEdges, number, "expected I J and 9 rotation entries");
    NamedRotationPrior prior;
    try {
      R_ij = RotationMatrixFromQuaternion(ValidPriorRotationMatrix(R_ij));
    } catch (const std::invalid_argument& error) {
      Malformed(kOneDsfmEdges, number, error.what());
    }
    prior.image_name1 = NameAt(names, i, kOneDsfmList, number);
    prior.image_name2 = NameAt(names, j, kOneDsfmList, number);
    prior.cam2_from_cam1 = QuaternionFromRotationMatrix((kBundlerFromColmap * R_ij * kBundlerFromColmap).transpose());
    prior.sigma_rad = kNaN;
    prior.score = kNaN;
    priors.push_back(prior);
  });
  return priors;
}

PriorFiles WriteG2o(const std::vector<NamedRotationPrior>& priors, double default_sigma_rad) {
  std::unordered_map<std::string, int> index_of;
  const std::vector<std::string> names = IndexNames(priors, &index_of);
  std::ostringstream out;
  out << std::setprecision(17);
  for (size_t v = 0; v < names.size(); ++v) out << "VERTEX_SE3:QUAT " << v << " 0 0 0 0 0 0 1\n";
  for (const NamedRotationPrior& prior : priors) {
    // T_1^-1 T_2 with world_from_body poses is cam1_from_cam2 = (cam2_from_cam1)^T.
    const QuaternionWxyz q = InverseQuaternion(prior.cam2_from_cam1);
    const double sigma = std::isnan(prior.sigma_rad) ? default_sigma_rad : prior.sigma_rad;
    const double rotation_information = 4.0 / (sigma * sigma);
    out << "EDGE_SE3:QUAT " << index_of.at(prior.image_name1) << " " << index_of.at(prior.image_name2) << " 0 0 0 "
        << q(1) << " " << q(2) << " " << q(3) << " " << q(0);
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c)
        out << " " << (r != c ? 0.0 : r < 3 ? kG2oTranslationInformation : rotation_information);
    out << "\n";
  }
  return {{kG2oFile, out.str()}, {kG2oNames, NamesFile(names)}};
}

std::vector<NamedRotationPrior> ReadG2o(const std::function<std::string(const std::string&)>& read_file) {
  const std::vector<std::string> names = ReadNames(read_file(kG2oNames));
  std::vector<NamedRotationPrior> priors;
  ForEachDataLine(read_file(kG2oFile), [&](const std::string& line, int number) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    if (tag != "EDGE_SE3:QUAT") return;  // vertices carry no measurement
    long i, j;
    double t[3], x, y, z, w, information[21];
    fields >> i >> j;
    for (double* value : {&t[0], &t[1], &t[2], &x, &y, &z, &w}) fields >> Number{value};
    for (double& value : information) fields >> Number{&value};
    if (!fields) Malformed(kG2oFile, number, "expected EDGE_SE3:QUAT I J tx ty tz qx qy qz qw and 21 values");
    NamedRotationPrior prior;
    prior.image_name1 = NameAt(names, i, kG2oNames, number);
    prior.image_name2 = NameAt(names, j, kG2oNames, number);
    // The quaternion block of the upper triangle: entries (3,3), (4,4), (5,5) are indices 15, 18, 20.
    const double rotation_information = (information[15] + information[18] + information[20]) / 3.0;
    if (!std::isfinite(rotation_information)) Malformed(kG2oFile, number, "rotation information is not finite");
    prior.sigma_rad = rotation_information > 0.0 ? 2.0 / std::sqrt(rotation_information) : kNaN;
    prior.score = kNaN;
    prior.cam2_from_cam1 = QuaternionWxyz(w, x, y, z);
    Validate(&prior, kG2oFile, number);
    prior.cam2_from_cam1 = InverseQuaternion(prior.cam2_from_cam1);
    priors.push_back(prior);
  });
  return priors;
}

nlohmann::json NullableNumber(double value) {
  return std::isnan(value) ? nlohmann::json(nullptr) : nlohmann::json(value);
}

PriorFiles WriteJson(const std::vector<NamedRotationPrior>& priors) {
  nlohmann::json list = nlohmann::json::array();
  for (const NamedRotationPrior& prior : priors) {
    const QuaternionWxyz& q = prior.cam2_from_cam1;
    list.push_back({{"image1", prior.image_name1},
                    {"image2", prior.image_name2},
                    {"qvec", {q(0), q(1), q(2), q(3)}},
                    {"sigma_deg", NullableNumber(RadToDeg(prior.sigma_rad))},
                    {"source", prior.source},
                    {"score", NullableNumber(prior.score)}});
  }
  const nlohmann::json document = {
      {"convention", "qvec: Hamilton (w, x, y, z) of cam2_from_cam1 = R2 * R1^T, COLMAP camera axes"},
      {"priors", list}};
  return {{kJsonFile, document.dump(2) + "\n"}};
}

std::vector<NamedRotationPrior> ReadJson(const std::function<std::string(const std::string&)>& read_file) {
  std::vector<NamedRotationPrior> priors;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(read_file(kJsonFile));
    int index = 0;
    for (const nlohmann::json& entry : document.at("priors")) {
      ++index;
      NamedRotationPrior prior;
      prior.image_name1 = entry.at("image1").get<std::string>();
      prior.image_name2 = entry.at("image2").get<std::string>();
      const std::vector<double> q = entry.at("qvec").get<std::vector<double>>();
      if (q.size() != 4) Malformed(kJsonFile, index, "qvec must have 4 values");
      prior.cam2_from_cam1 = QuaternionWxyz(q[0], q[1], q[2], q[3]);
      const auto number = [&](const char* key) {
        return entry.contains(key) && !entry.at(key).is_null() ? entry.at(key).get<double>() : kNaN;
      };
      prior.sigma_rad = DegToRad(number("sigma_deg"));
      prior.score = number("score");
      prior.source = entry.value("source", "");
      Validate(&prior, kJsonFile, index);
      priors.push_back(prior);
    }
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(std::string(kJsonFile) + ": " + error.what());
  }
  return priors;
}

}  // namespace

PriorFormat PriorFormatFromName(const std::string& name) {
  if (name == "glomap") return PriorFormat::kGlomap;
  if (name == "1dsfm") return PriorFormat::kOneDsfm;
  if (name == "g2o") return PriorFormat::kG2o;
  if (name == "json") return PriorFormat::kJson;
  throw std::invalid_argument("unknown prior format '" + name + "' (glomap, 1dsfm, g2o or json)");
}

PriorFiles WritePriorFiles(PriorFormat format, const std::vector<NamedRotationPrior>& priors,
                           double default_sigma_rad) {
  for (const NamedRotationPrior& prior : priors) {
    CheckName(prior.image_name1, format);
    CheckName(prior.image_name2, format);
    try {
      ValidPriorQuaternion(prior.cam2_from_cam1);
      ValidPriorSigmaRad(prior.sigma_rad);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("the prior of " + prior.image_name1 + " and " + prior.image_name2 + ": " +
                                  error.what());
    }
    if (prior.source.find_first_of(" \t\r\n") != std::string::npos && format == PriorFormat::kGlomap) {
      throw std::invalid_argument("prior source '" + prior.source + "' has whitespace");
    }
  }
  switch (format) {
    case PriorFormat::kGlomap:
      return WriteGlomap(priors);
    case PriorFormat::kOneDsfm:
      return WriteOneDsfm(priors);
    case PriorFormat::kG2o:
      return WriteG2o(priors, default_sigma_rad);
    case PriorFormat::kJson:
      return WriteJson(priors);
  }
  return {};
}

std::vector<NamedRotationPrior> ReadPriorFiles(PriorFormat format,
                                               const std::function<std::string(const std::string&)>& read_file) {
  std::vector<NamedRotationPrior> priors;
  std::string file;
  switch (format) {
    case PriorFormat::kGlomap:
      priors = ReadGlomap(read_file);
      file = kGlomapFile;
      break;
    case PriorFormat::kOneDsfm:
      priors = ReadOneDsfm(read_file);
      file = kOneDsfmEdges;
      break;
    case PriorFormat::kG2o:
      priors = ReadG2o(read_file);
      file = kG2oFile;
      break;
    case PriorFormat::kJson:
      priors = ReadJson(read_file);
      file = kJsonFile;
      break;
  }
  RejectDuplicatePairs(priors, file);
  return priors;
}

}  // namespace colmapx
