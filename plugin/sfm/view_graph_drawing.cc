#include "plugin/sfm/view_graph_drawing.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace colmapx {
namespace {

constexpr int kSize = 800;

cv::Scalar ModelColour(int model) {
  static const cv::Scalar palette[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188}};
  return palette[model % 8];
}

void DashedLine(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour) {
  const double length = cv::norm(b - a);
  const int dashes = std::max(1, static_cast<int>(length / 12.0));
  for (int k = 0; k < dashes; k += 2) {
    cv::line(image, a + (b - a) * (static_cast<double>(k) / dashes),
             a + (b - a) * (static_cast<double>(k + 1) / dashes), colour, 2, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat DrawViewGraph(const ViewGraph& graph, const std::map<ImageId, int>& model_of_image, const std::string& title,
                      bool draw_priors) {
  cv::Mat image(kSize, kSize, CV_8UC3, cv::Scalar(255, 255, 255));
  std::map<ImageId, cv::Point2d> position;
  const double radius = 0.38 * kSize;
  int k = 0;
  for (const auto& [id, name] : graph.image_names) {  // ids in database order = name order for our imports
    const double angle = 2.0 * M_PI * k++ / graph.image_names.size() - M_PI / 2;
    position[id] = {kSize / 2 + radius * std::cos(angle), kSize / 2 + 20 + radius * std::sin(angle)};
  }
  for (const RelativeRotationEdge& edge : graph.edges) {
    if (edge.source == EdgeSource::kTwoViewGeometry) {
      cv::line(image, position[edge.image_id1], position[edge.image_id2], cv::Scalar(190, 190, 190), 1, cv::LINE_AA);
    }
  }
  if (draw_priors) {
    for (const RelativeRotationEdge& edge : graph.edges) {
      if (edge.source == EdgeSource::kRotationPrior) {
        DashedLine(image, position[edge.image_id1], position[edge.image_id2], cv::Scalar(0, 140, 255));
      }
    }
  }
  for (const auto& [id, point] : position) {
    const auto it = model_of_image.find(id);
    cv::circle(image, point, 9, it == model_of_image.end() ? cv::Scalar(160, 160, 160) : ModelColour(it->second),
               cv::FILLED, cv::LINE_AA);
    cv::circle(image, point, 9, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  int models = 0;
  for (const auto& [id, model] : model_of_image) models = std::max(models, model + 1);
  cv::putText(image, title, {20, 35}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  const std::string legend = std::to_string(graph.image_names.size()) + " images, " + std::to_string(models) +
                             " model(s), " + std::to_string(graph.image_names.size() - model_of_image.size()) +
                             " unregistered; grey: verified pairs" + (draw_priors ? ", orange dashed: priors" : "");
  cv::putText(image, legend, {20, kSize - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return image;
}

}  // namespace colmapx
