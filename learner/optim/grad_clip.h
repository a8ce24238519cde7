// Global gradient-norm clipping, as torch.nn.utils.clip_grad_norm_: the L2 norm over all
// gradients at once; if it exceeds max_norm, every gradient is scaled by max_norm / (norm + 1e-6).
#pragma once

#include <cstdint>

namespace qs {

// sqrt(Σ g²) accumulated in double. NaN or Inf if any gradient is.
double GlobalNorm(const float* grads, int64_t n);

// Clips grads [n] in place and returns the norm before clipping. A non-finite norm leaves the
// gradients untouched (the caller skips the update).
double ClipGradNorm(float* grads, int64_t n, double max_norm);

}  // namespace qs
