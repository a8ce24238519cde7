// 16-bit fixed-point weights that OpenCV 4.6's dnn can load: the storage qs-export uses to fit a
// policy into half of its fp32 size (docs/deployment.md, "Size").
//
// OpenCV 4.6 refuses FLOAT16 initializers ("Unsupported data type: FLOAT16"), ignores Gemm's
// alpha, and folds Mul of two constants only when their shapes are equal; it does load INT8
// initializers behind a Cast to float. So a weight matrix W [rows, cols] is stored per row r as
//   W[r, j] = scale[r] * (256 * hi[r, j] + lo[r, j]),  hi, lo int8,  scale[r] = max_j |W[r, j]| / 32512
// i.e. a 16-bit integer per weight, split into two int8 planes. The graph rebuilds the integers
// q = 256 hi + lo from constants alone (folded when the model loads) and computes
//   y = (x·qᵀ) ⊙ scale,
// the scale multiplying the Gemm's output (a variable), which OpenCV supports. The rounding error of
// a weight is at most max|W[r, :]| / 65024, smaller than fp16's relative 2^-11 for every weight
// above 1/32 of its row's largest.
#pragma once

#include <cstdint>
#include <vector>

namespace qs::exporter {

struct Fixed16 {
  std::vector<int8_t> hi, lo;  // [rows, cols]
  std::vector<float> scale;    // [rows]
};

inline constexpr int kFixed16Max = 127 * 256;  // |256 hi + lo| <= 32512

// w [rows, cols] row-major, finite.
Fixed16 ToFixed16(const float* w, int64_t rows, int64_t cols);
// The value element (r, j) stands for, in float: scale[r] * (256 hi + lo).
float Fixed16Value(const Fixed16& f, int64_t cols, int64_t r, int64_t j);

}  // namespace qs::exporter
