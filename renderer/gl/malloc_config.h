// ConfigureMallocForLlvmpipe: keeps glibc from returning freed heap to the
// kernel after every frame.
//
// Mesa's llvmpipe frees and reallocates its scene bins every frame; with glibc's
// default 128 KiB M_TRIM_THRESHOLD each frame then costs ~1200 minor page faults,
// which made rendering 3x slower on the project's VMs (TOOLCHAIN.md §4, pitfall
// 1). The fix raises M_TRIM_THRESHOLD to 256 MiB and M_TOP_PAD to 64 MiB.
// GlContext::Create calls it; binaries (sfsat, tests, benchmarks) may also call
// it first thing in main. Idempotent and thread-safe; calling it twice is harmless.
#pragma once

namespace sfsat {

void ConfigureMallocForLlvmpipe();

}  // namespace sfsat
