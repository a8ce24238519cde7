#include "actor/belief/egocentric_maps.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "common/config.h"

namespace qs {

void ValidateMaps(const MapConfig& c) {
  RequireRange("env.maps.size_px", c.size_px(), 8, 1024);
  RequireRange("env.maps.local_extent", c.local_extent(), 0.5f, 100.0f);
}

EgocentricMaps::EgocentricMaps(const MapConfig& cfg, float floor_x, float floor_y, float cell_size)
    : size_(cfg.size_px()), local_extent_(cfg.local_extent()), cell_(cell_size) {
  ValidateMaps(cfg);
  // Twice the floor diagonal, plus 2 px of margin on each side so that interpolation never
  // clips the floor's far corner when the drone stands in the opposite one.
  global_extent_ = 2.0f * std::hypot(floor_x, floor_y) * size_ / (size_ - 4.0f);
  const double px_per_m = size_ / static_cast<double>(global_extent_);
  global_src_size_ = cv::Size(std::max(1, static_cast<int>(std::lround(floor_x * px_per_m))),
                              std::max(1, static_cast<int>(std::lround(floor_y * px_per_m))));
}

cv::Matx23d EgocentricMaps::PixelToGrid(const Pose& pose, float extent_m, int size_px, double kx, double ky) {
  // Output pixel (u, v) (OpenCV: centre at integer coordinates) lies right = (u + 0.5 - s/2) m/px
  // and ahead = (s/2 - v - 0.5) m/px of the drone. World = pos + ahead * f + right * r with
  // f = (cos yaw, sin yaw), r = (sin yaw, -cos yaw). Grid column = x kx - 0.5, row = y ky - 0.5.
  const double m = extent_m / static_cast<double>(size_px);
  const double half = 0.5 * size_px;
  const double c = std::cos(static_cast<double>(pose.yaw)), s = std::sin(static_cast<double>(pose.yaw));
  // x = px + (half - v - 0.5) m c + (u + 0.5 - half) m s
  // y = py + (half - v - 0.5) m s - (u + 0.5 - half) m c
  const double x0 = pose.position.x() + (half - 0.5) * m * c + (0.5 - half) * m * s;
  const double y0 = pose.position.y() + (half - 0.5) * m * s - (0.5 - half) * m * c;
  return cv::Matx23d(kx * m * s, -kx * m * c, kx * x0 - 0.5,  //
                     -ky * m * c, -ky * m * s, ky * y0 - 0.5);
}

void EgocentricMaps::Render(const BeliefMap& belief, const Pose& pose, uint8_t* local_out, uint8_t* global_out) {
  // The entropy grid as an image: row j = y index, column i = x index (not flipped; the affine
  // map handles orientation).
  const cv::Mat grid(belief.ny(), belief.nx(), CV_32F, const_cast<float*>(belief.entropy().data()));
  cv::Mat local(size_, size_, CV_8U, local_out);
  cv::Mat global(size_, size_, CV_8U, global_out);
  // warpAffine cannot scale while it converts, so warp the 0..1 floats, then convert to 0..255.
  cv::Mat tmp;
  cv::warpAffine(grid, tmp, PixelToGrid(pose, local_extent_, size_, 1.0 / cell_, 1.0 / cell_), cv::Size(size_, size_),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  tmp.convertTo(local, CV_8U, 255.0);
  cv::resize(grid, global_src_, global_src_size_, 0, 0, cv::INTER_AREA);
  const double kx = global_src_size_.width / static_cast<double>(belief.nx() * cell_);
  const double ky = global_src_size_.height / static_cast<double>(belief.ny() * cell_);
  cv::warpAffine(global_src_, tmp, PixelToGrid(pose, global_extent_, size_, kx, ky), cv::Size(size_, size_),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  tmp.convertTo(global, CV_8U, 255.0);
}

}  // namespace qs
