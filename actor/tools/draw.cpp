#include "actor/tools/draw.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

#include "actor/sim/embree_scene.h"
#include "common/error.h"

namespace qs {
namespace {

// World (x, y) to image pixel with north up.
cv::Point2f ToPixel(float x, float y, double s, double height_m) {
  return {static_cast<float>(x * s), static_cast<float>((height_m - y) * s)};
}

std::vector<cv::Point> Footprint(const Solid& solid, double s, double height_m) {
  Eigen::Vector3f corners[8];
  SolidCorners(solid, corners);
  // Corners 0, 1, 3, 2 go round the bottom face.
  std::vector<cv::Point> poly;
  for (int i : {0, 1, 3, 2}) {
    const cv::Point2f p = ToPixel(corners[i].x(), corners[i].y(), s, height_m);
    poly.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  return poly;
}

void DrawSolids(const World& w, double s, cv::Mat* img, bool filled) {
  for (const Solid& solid : w.solids) {
    const auto poly = Footprint(solid, s, w.size_y);
    switch (solid.kind) {
      case SolidKind::kFloor:
      case SolidKind::kCeiling:
      case SolidKind::kOuterWall:
        break;
      case SolidKind::kWall:
        cv::fillConvexPoly(*img, poly, cv::Scalar(0, 0, 0), cv::LINE_AA);
        break;
      case SolidKind::kBlocker:
        if (solid.center.z() - solid.half.z() <= 1e-3f) {
          cv::fillConvexPoly(*img, poly, cv::Scalar(30, 30, 160), cv::LINE_AA);
        } else {
          cv::polylines(*img, poly, true, cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
        }
        break;
      case SolidKind::kBox:
        if (filled) cv::fillConvexPoly(*img, poly, cv::Scalar(150, 150, 150), cv::LINE_AA);
        cv::polylines(*img, poly, true, cv::Scalar(70, 70, 70), 1, cv::LINE_AA);
        break;
    }
  }
}

void DrawArrow(const Pose& p, double s, double height_m, const cv::Scalar& colour, cv::Mat* img) {
  const cv::Point2f a = ToPixel(p.position.x(), p.position.y(), s, height_m);
  const cv::Point2f b = ToPixel(p.position.x() + 0.5f * std::cos(p.yaw), p.position.y() + 0.5f * std::sin(p.yaw), s, height_m);
  cv::circle(*img, a, std::max(2, static_cast<int>(0.1 * s)), colour, cv::FILLED, cv::LINE_AA);
  cv::arrowedLine(*img, a, b, colour, 2, cv::LINE_AA, 0, 0.3);
}

}  // namespace

void DrawLabel(cv::Mat* img, const std::string& text, cv::Point at, double scale) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
}

cv::Mat FitSquare(const cv::Mat& img, int size) {
  cv::Mat out;
  cv::resize(img, out, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
  return out;
}

cv::Mat DrawWorldTopDown(const World& w, double s) {
  cv::Mat img(static_cast<int>(std::lround(w.size_y * s)), static_cast<int>(std::lround(w.size_x * s)), CV_8UC3,
              cv::Scalar(245, 245, 245));
  DrawSolids(w, s, &img, true);
  for (const auto& t : w.targets) {
    cv::circle(img, ToPixel(t.x(), t.y(), s, w.size_y), std::max(2, static_cast<int>(0.08 * s)), cv::Scalar(0, 0, 230),
               cv::FILLED, cv::LINE_AA);
  }
  DrawArrow(w.start, s, w.size_y, cv::Scalar(0, 160, 0), &img);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), cv::Scalar(0, 0, 0), 2);
  return img;
}

cv::Mat DrawEntropyTopDown(const World& w, const BeliefMap& b, double s) {
  cv::Mat grid(b.ny(), b.nx(), CV_8UC3);
  for (int j = 0; j < b.ny(); ++j) {
    for (int i = 0; i < b.nx(); ++i) {
      const int c = j * b.nx() + i;
      // Row 0 of the picture is the north edge: flip j.
      cv::Vec3b& px = grid.at<cv::Vec3b>(b.ny() - 1 - j, i);
      if (!b.observable(c)) {
        px = cv::Vec3b(140, 90, 60);
      } else {
        const uint8_t v = static_cast<uint8_t>(std::lround(40 + 215 * b.entropy()[c]));
        px = cv::Vec3b(v, v, v);
      }
    }
  }
  cv::Mat img;
  cv::resize(grid, img, cv::Size(static_cast<int>(std::lround(w.size_x * s)), static_cast<int>(std::lround(w.size_y * s))), 0, 0,
             cv::INTER_NEAREST);
  DrawSolids(w, s, &img, false);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), cv::Scalar(0, 0, 0), 2);
  return img;
}

void DrawTrajectory(const std::vector<Pose>& poses, double s, double height_m, cv::Mat* img) {
  if (poses.empty()) return;
  for (size_t i = 1; i < poses.size(); ++i) {
    const double t = static_cast<double>(i) / poses.size();
    // Light to dark along the flight (the thesis's Fig. 5.1 convention), in a green-blue ramp.
    const cv::Scalar colour(255 * (1 - 0.6 * t), 220 * (1 - t) + 20, 60 * (1 - t));
    cv::line(*img, ToPixel(poses[i - 1].position.x(), poses[i - 1].position.y(), s, height_m),
             ToPixel(poses[i].position.x(), poses[i].position.y(), s, height_m), colour, 2, cv::LINE_AA);
  }
  DrawArrow(poses.front(), s, height_m, cv::Scalar(0, 160, 0), img);
  DrawArrow(poses.back(), s, height_m, cv::Scalar(0, 0, 200), img);
}

cv::Mat DrawDepth(const float* depth, int width, int height, float depth_max) {
  cv::Mat gray(height, width, CV_8U);
  for (int k = 0; k < width * height; ++k) {
    const float d = std::min(depth[k], depth_max) / depth_max;
    gray.data[k] = static_cast<uint8_t>(std::lround(255 * (1 - d)));
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_INFERNO);
  return colour;
}

cv::Mat DrawObservationImage(const uint8_t* data, int size, int factor) {
  const cv::Mat img(size, size, CV_8U, const_cast<uint8_t*>(data));
  cv::Mat big, colour;
  cv::resize(img, big, cv::Size(size * factor, size * factor), 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(big, colour, cv::COLOR_GRAY2BGR);
  return colour;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw IoError("cannot write " + path + ": " + e.what());
  }
  if (!ok) throw IoError("cannot write " + path);
}

void OpenMp4(cv::VideoWriter* video, const std::string& path, double fps, cv::Size frame_size) {
  for (const char* fourcc : {"avc1", "mp4v"}) {
    try {
      if (video->open(path, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), fps, frame_size))
        return;
    } catch (const cv::Exception&) {
      // An encoder this build lacks: try the next.
    }
  }
  throw IoError("cannot open video " + path + " for writing (OpenCV VideoWriter, neither avc1 nor mp4v)");
}

}  // namespace qs
