// Learning-rate schedule of the thesis (§4.1): 2.5e-4, dropping to 1.0e-4 after 2.5 M env steps.
#pragma once

#include <cstdint>

namespace qs {

struct StepSchedule {
  float initial = 2.5e-4f;
  float late = 1.0e-4f;
  int64_t drop_at = 2500000;  // env steps
  // The rate for an update that starts after env_steps steps of experience.
  float At(int64_t env_steps) const { return env_steps < drop_at ? initial : late; }
};

}  // namespace qs
