// Adam (Kingma & Ba) over one flat parameter buffer, exactly torch.optim.Adam's arithmetic:
//   m <- β1 m + (1 - β1) g,   v <- β2 v + (1 - β2) g²
//   p <- p - lr / (1 - β1^t) · m / (sqrt(v) / sqrt(1 - β2^t) + ε)
// The moments m and v have the parameters' layout (one value per parameter), so a checkpoint
// stores them beside the weights and they travel with the same layout hash.
#pragma once

#include <cstdint>
#include <vector>

namespace qs {

struct AdamConfig {
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-5f;  // Table 4.1's implementations use 1e-5, not torch's 1e-8
};

class Adam {
 public:
  Adam(int64_t num_params, const AdamConfig& cfg);

  // One step: params [n] -= update(grads [n]). Increments step().
  void Step(float* params, const float* grads, float lr);

  int64_t step() const { return step_; }
  int64_t size() const { return static_cast<int64_t>(m_.size()); }
  const AdamConfig& config() const { return cfg_; }
  // The moments, [n] each, for checkpoints and for the update's rollback on NaN.
  std::vector<float>& m() { return m_; }
  std::vector<float>& v() { return v_; }
  const std::vector<float>& m() const { return m_; }
  const std::vector<float>& v() const { return v_; }
  void set_step(int64_t step) { step_ = step; }

 private:
  AdamConfig cfg_;
  std::vector<float> m_, v_;
  int64_t step_ = 0;
};

}  // namespace qs
