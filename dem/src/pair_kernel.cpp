// The instruction set of the pair loop's block kernel (pair_kernel.hpp),
// chosen once per process.
#include "pair_kernel.hpp"

#include <cstdlib>
#include <cstring>

namespace forcenet::dem::detail {

KernelIsa kernel_isa() {
  static const KernelIsa isa = [] {
    const char* forced = std::getenv("FORCENET_DEM_KERNEL");
    if (forced != nullptr && std::strcmp(forced, "baseline") == 0) return KernelIsa::Baseline;
#ifdef FORCENET_DEM_HAVE_AVX2_KERNEL
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return KernelIsa::Avx2;
#endif
    return KernelIsa::Baseline;
  }();
  return isa;
}

}  // namespace forcenet::dem::detail
