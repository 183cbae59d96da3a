// Linked into every executable of an AVX2 build. Compiled without AVX (see
// cmake/simd.cmake) and run as an early constructor, so that on a CPU
// without AVX2/FMA the program stops with a message instead of dying on an
// illegal instruction somewhere in Eigen.
#include <cstdio>
#include <cstdlib>

namespace {

__attribute__((constructor(101))) void RequireAvx2AndFma() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return;
  std::fputs(
      "m3po: this build uses AVX2 and FMA instructions (M3PO_SIMD=avx2), which this CPU lacks;\n"
      "reconfigure with -DM3PO_SIMD=sse2 (or auto on the machine that runs it) and rebuild.\n",
      stderr);
  std::_Exit(70);  // EX_SOFTWARE
}

}  // namespace
