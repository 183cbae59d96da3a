# SIMD level of the whole build.
#   auto (default): avx2 when the configuring machine has AVX2 and FMA, else sse2
#   avx2: -mavx2 -mfma; every executable refuses to start on a CPU without them
#   sse2: x86-64 baseline
# Not -march=native: Eigen 3.4's float GEMM is about 4x slower with AVX-512
# than with AVX2+FMA on these machines (docs/performance.md).
set(M3PO_SIMD "auto" CACHE STRING "SIMD level: auto, avx2 or sse2")
set_property(CACHE M3PO_SIMD PROPERTY STRINGS auto avx2 sse2)

if(M3PO_SIMD STREQUAL "auto")
  include(CheckCXXSourceRuns)
  check_cxx_source_runs([[
    int main() {
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 0 : 1;
    }]] M3PO_CPU_HAS_AVX2_FMA)
  if(M3PO_CPU_HAS_AVX2_FMA)
    set(M3PO_SIMD_RESOLVED avx2)
  else()
    set(M3PO_SIMD_RESOLVED sse2)
  endif()
elseif(M3PO_SIMD STREQUAL "avx2" OR M3PO_SIMD STREQUAL "sse2")
  set(M3PO_SIMD_RESOLVED ${M3PO_SIMD})
else()
  message(FATAL_ERROR "M3PO_SIMD must be auto, avx2 or sse2, got '${M3PO_SIMD}'")
endif()
message(STATUS "m3po SIMD level: ${M3PO_SIMD_RESOLVED} (M3PO_SIMD=${M3PO_SIMD})")

if(M3PO_SIMD_RESOLVED STREQUAL "avx2")
  add_compile_options(-mavx2 -mfma)
  add_library(m3po_cpu_guard OBJECT ${CMAKE_CURRENT_LIST_DIR}/cpu_guard.cc)
  # Later flags win: the guard itself must run on any x86-64 CPU.
  target_compile_options(m3po_cpu_guard PRIVATE -mno-avx -mno-avx2 -mno-fma)
endif()

# Adds the guard to every executable below `dir` (call after add_subdirectory).
function(m3po_guard_executables dir)
  if(NOT TARGET m3po_cpu_guard)
    return()
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      target_sources(${t} PRIVATE $<TARGET_OBJECTS:m3po_cpu_guard>)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(s IN LISTS subdirs)
    m3po_guard_executables(${s})
  endforeach()
endfunction()
