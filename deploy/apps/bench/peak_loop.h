// Register-only multiply-add loops: the arithmetic peak of one core, the ceiling against which
// qs-bench nn states how close the GEMMs come (fp32 vfmadd231ps, bf16 vdpbf16ps; 512-bit).
#pragma once

#include <cstdint>

namespace qs::bench {

// Multiply-adds per second on the calling thread over about `seconds`: independent accumulator
// chains kept in registers, nothing loaded or stored in the loop.
double Fp32FmaPeak(double seconds);
// Each vdpbf16ps does 32 bf16 multiply-adds into 16 fp32 sums. 0 where the CPU has no AVX512_BF16.
double Bf16DotPeak(double seconds);

}  // namespace qs::bench
