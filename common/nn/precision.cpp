#include "common/nn/precision.h"

#include <cpuid.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>

#include "common/config/text_config.h"

namespace qs::nn {

Precision ParsePrecision(std::string_view field, std::string_view value) {
  if (value == "fp32") return Precision::kFp32;
  if (value == "bf16") return Precision::kBf16;
  Require(false, field, std::string(value), "one of fp32, bf16");
  return Precision::kFp32;
}

const char* PrecisionName(Precision p) { return p == Precision::kBf16 ? "bf16" : "fp32"; }

namespace {

bool CpuidHasBf16() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx) || !(ecx & (1u << 27))) return false;  // OSXSAVE
  uint32_t xcr0_lo = 0, xcr0_hi = 0;
  __asm__ volatile("xgetbv" : "=a"(xcr0_lo), "=d"(xcr0_hi) : "c"(0));
  const uint32_t zmm_state = (1u << 1) | (1u << 2) | (1u << 5) | (1u << 6) | (1u << 7);  // SSE, AVX, opmask, ZMM
  if ((xcr0_lo & zmm_state) != zmm_state) return false;
  if (!__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx) || !(ebx & (1u << 16))) return false;  // AVX512F
  if (eax < 1) return false;  // no subleaf 1
  __get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx);
  return (eax & (1u << 5)) != 0;  // AVX512_BF16
}

bool ForcedOff() {
  const char* v = std::getenv("QS_NO_BF16");
  return v && *v && std::string_view(v) != "0";
}

}  // namespace

bool CpuHasBf16() {
  if (ForcedOff()) return false;
  static const bool has = CpuidHasBf16();
  return has;
}

Precision RunnablePrecision(Precision requested) {
  if (requested != Precision::kBf16 || CpuHasBf16()) return requested;
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    spdlog::warn("network.precision bf16: this CPU has no AVX512_BF16{}; the network runs in fp32",
                 ForcedOff() ? " (QS_NO_BF16 is set)" : "");
  return Precision::kFp32;
}

}  // namespace qs::nn
