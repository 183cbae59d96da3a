// A process-wide allocator setting for programs that train (m3po, the
// benchmarks); a library must not change it behind its caller's back.
#pragma once

#include <malloc.h>

namespace m3po::agent {

// Eigen allocates its GEMM packing blocks (about 256 KB at the SAC shapes) on
// every product; with glibc's defaults the heap is trimmed and regrown around
// each one and the page faults nearly double a SAC update (27 vs 15 ms,
// docs/performance.md). Keeping freed memory for reuse avoids that.
inline void RetainFreedHeapMemory() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
}

}  // namespace m3po::agent
