// Shapes and Eigen views over raw buffers: the vocabulary every layer in common/nn uses.
//
// Layers never own memory. They read and write flat buffers whose shapes are stated in comments
// at every declaration ("x [N, in]" means N rows of `in` contiguous values, row-major), and map
// them as row-major Eigen matrices for the GEMMs. Scalar T is float in production and double in
// the finite-difference gradient checks; every layer is instantiated for both.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace qs::nn {

using Shape = std::vector<int64_t>;

// Product of the dimensions (1 for a scalar shape {}).
int64_t Numel(const Shape& shape);

// "[256, 3136]", for layouts and error messages.
std::string ShapeString(const Shape& shape);

template <typename T>
using MatR = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;

// A [rows, cols] row-major view of ptr.
template <typename T>
inline Eigen::Map<MatR<T>> Mat(T* ptr, int64_t rows, int64_t cols) {
  return Eigen::Map<MatR<T>>(ptr, rows, cols);
}
template <typename T>
inline Eigen::Map<const MatR<T>> Mat(const T* ptr, int64_t rows, int64_t cols) {
  return Eigen::Map<const MatR<T>>(ptr, rows, cols);
}
template <typename T>
inline Eigen::Map<RowVec<T>> Row(T* ptr, int64_t n) {
  return Eigen::Map<RowVec<T>>(ptr, n);
}
template <typename T>
inline Eigen::Map<const RowVec<T>> Row(const T* ptr, int64_t n) {
  return Eigen::Map<const RowVec<T>>(ptr, n);
}

// A buffer that starts on a 64-byte boundary. Eigen's vectorised loops for small products and
// reductions start at the first aligned element, so where a buffer lies decides the order of
// their sums. Two networks (an uninterrupted learner and a restored one) whose buffers lie at
// different alignments then compute the same update to within rounding, not bit for bit. With
// every workspace aligned, the order depends on the shapes alone.
template <typename T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

// Grows v to at least n elements (never shrinks, so repeated calls do not reallocate) and returns
// its data. Contents are unspecified.
template <typename T, typename Alloc>
inline T* Reserve(std::vector<T, Alloc>& v, int64_t n) {
  if (static_cast<int64_t>(v.size()) < n) v.resize(static_cast<size_t>(n));
  return v.data();
}

}  // namespace qs::nn
