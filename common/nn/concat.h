// Concatenation along the feature dimension, and its backward (the split).
//
// PolicyNet joins the three image encodings and the action embedding into the LSTM input
// ([N, 256 + 256 + 256 + 64] = [N, 832]); the copy costs 832 values per sample, nothing next to
// the GEMMs, and keeps every layer's output a plain [N, width] buffer.
#pragma once

#include <cstdint>
#include <vector>

namespace qs::nn {

// parts[k] [N, widths[k]] -> y [N, Σ widths] (overwritten).
template <typename T>
void ConcatForward(int64_t n, const std::vector<const T*>& parts, const std::vector<int64_t>& widths, T* y);

// dy [N, Σ widths] -> dparts[k] [N, widths[k]] += the matching columns (null entries skipped).
template <typename T>
void ConcatBackward(int64_t n, const std::vector<T*>& dparts, const std::vector<int64_t>& widths, const T* dy);

}  // namespace qs::nn
