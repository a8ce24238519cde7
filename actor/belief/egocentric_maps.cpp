#include "actor/belief/egocentric_maps.h"

#include <algorithm>
#include <cmath>

#include "common/config/text_config.h"
#include "common/config/env_config.h"

namespace qs {

EgocentricMaps::EgocentricMaps(const MapConfig& cfg, float floor_x, float floor_y, float cell_size)
    : size_(cfg.size_px()), local_extent_(cfg.local_extent()), cell_(cell_size) {
  ValidateMaps(cfg);
  // Twice the floor diagonal, plus 2 px of margin on each side so that interpolation never
  // clips the floor's far corner when the drone stands in the opposite one.
  global_extent_ = 2.0f * std::hypot(floor_x, floor_y) * size_ / (size_ - 4.0f);
  // The largest integer reduction that keeps the reduced grid at least as fine as the map.
  const double cells_per_px = global_extent_ / size_ / cell_size;
  global_factor_ = std::max(1, static_cast<int>(std::floor(cells_per_px)));
  const int nx = static_cast<int>(std::lround(floor_x / cell_size)), ny = static_cast<int>(std::lround(floor_y / cell_size));
  while (nx % global_factor_ != 0 || ny % global_factor_ != 0) --global_factor_;
  global_src_.assign(static_cast<size_t>(nx / global_factor_) * (ny / global_factor_), 0.0f);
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

void WarpBilinear(const float* src, int sw, int sh, const cv::Matx23d& m, int size, float scale, uint8_t* out,
                  std::vector<float>* padded) {
  // Copy src into a buffer with a one-sample zero border, so that every sample whose four taps
  // touch the source reads them without bounds checks; samples further out are 0. This is what
  // BORDER_CONSTANT 0 means.
  const int pw = sw + 2, ph = sh + 2;
  padded->assign(static_cast<size_t>(pw) * ph, 0.0f);
  for (int y = 0; y < sh; ++y) std::copy_n(src + y * sw, sw, padded->data() + (y + 1) * pw + 1);
  const float* p = padded->data();
  const float a00 = static_cast<float>(m(0, 0)), a01 = static_cast<float>(m(0, 1)), a02 = static_cast<float>(m(0, 2));
  const float a10 = static_cast<float>(m(1, 0)), a11 = static_cast<float>(m(1, 1)), a12 = static_cast<float>(m(1, 2));
  for (int v = 0; v < size; ++v) {
    const float bx = a01 * v + a02 + 1.0f, by = a11 * v + a12 + 1.0f;  // +1: padded coordinates
    uint8_t* row = out + v * size;
    // Only the columns whose sample can touch the source: solve 0 <= x < pw, 0 <= y < ph for u.
    float lo = 0.0f, hi = static_cast<float>(size);
    auto clip = [&](float a, float b, float limit) {  // keep u with -1 <= a u + b < limit
      if (a == 0.0f) {
        if (!(b >= -1.0f && b < limit)) hi = lo;
        return;
      }
      float u0 = (-1.0f - b) / a, u1 = (limit - b) / a;
      if (u0 > u1) std::swap(u0, u1);
      lo = std::max(lo, std::floor(u0));
      hi = std::min(hi, std::ceil(u1) + 1.0f);
    };
    clip(a00, bx, static_cast<float>(pw));
    clip(a10, by, static_cast<float>(ph));
    // Clamp as floats first: a nearly axis-aligned map gives bounds far outside int range.
    const int u_lo = static_cast<int>(std::clamp(lo, 0.0f, static_cast<float>(size)));
    const int u_hi = std::max(u_lo, static_cast<int>(std::clamp(hi, 0.0f, static_cast<float>(size))));
    std::fill(row, row + u_lo, 0);
    std::fill(row + u_hi, row + size, 0);
    for (int u = u_lo; u < u_hi; ++u) {
      const float x = a00 * u + bx, y = a10 * u + by;
      const float fx = std::floor(x), fy = std::floor(y);
      const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
      float value = 0.0f;
      if (x0 >= 0 && y0 >= 0 && x0 < pw - 1 && y0 < ph - 1) {
        const float wx = x - fx, wy = y - fy;
        const float* t = p + y0 * pw + x0;
        value = (1 - wy) * ((1 - wx) * t[0] + wx * t[1]) + wy * ((1 - wx) * t[pw] + wx * t[pw + 1]);
      }
      row[u] = static_cast<uint8_t>(std::min(255.0f, value * scale + 0.5f));
    }
  }
}

void EgocentricMaps::Render(const BeliefMap& belief, const Pose& pose, uint8_t* local_out, uint8_t* global_out) {
  const int nx = belief.nx(), ny = belief.ny();
  const double k = 1.0 / cell_;
  if (local_out)
    WarpBilinear(belief.entropy().data(), nx, ny, PixelToGrid(pose, local_extent_, size_, k, k), size_, 255.0f,
                 local_out, &padded_);
  if (!global_out) return;
  // Global: area-average by an integer factor first (so small unexplored regions are not aliased
  // away), then warp the reduced grid.
  const int gw = nx / global_factor_, gh = ny / global_factor_;
  const float* e = belief.entropy().data();
  const float norm = 1.0f / (global_factor_ * global_factor_);
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      float sum = 0.0f;
      for (int dj = 0; dj < global_factor_; ++dj) {
        const float* row = e + (j * global_factor_ + dj) * nx + i * global_factor_;
        for (int di = 0; di < global_factor_; ++di) sum += row[di];
      }
      global_src_[j * gw + i] = sum * norm;
    }
  }
  const double kg = k / global_factor_;
  WarpBilinear(global_src_.data(), gw, gh, PixelToGrid(pose, global_extent_, size_, kg, kg), size_, 255.0f, global_out, &padded_);
}

}  // namespace qs
