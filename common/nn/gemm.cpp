#include "common/nn/gemm.h"

#include <mutex>

namespace qs::nn {

void UseExplicitThreading() {
  static std::once_flag once;
  std::call_once(once, [] { Eigen::setNbThreads(1); });
}

}  // namespace qs::nn
