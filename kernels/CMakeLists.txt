# egp_kernels: the hand-written kernels XNNPACK lacks (swish, sigmoid, add+act, SE gate, global
# average pool, zero-padded max-pool, nearest 2x upsample, the fused BiFPN weighted sum).
# Every op has a reference twin (_ref.cc, the spec) and a portable twin (_scalar.cc); x86-64 adds
# AVX2+FMA and AVX-512F twins, aarch64 a NEON twin. kernel_table() picks one at run time.

set(EGP_KERNEL_OPS
  add
  channel_scale
  global_avg_pool
  maxpool2d_zero
  sigmoid
  swish
  upsample2x_nearest
  weighted_sum
)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|x64)$")
  set(EGP_KERNELS_ARCH x86_64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(EGP_KERNELS_ARCH aarch64)
else()
  set(EGP_KERNELS_ARCH generic)
  message(STATUS "egopose kernels: no SIMD twins for '${CMAKE_SYSTEM_PROCESSOR}', scalar only")
endif()

add_library(egp_kernels STATIC
  isa.cc
  kernel_table.cc
  maxpool2d_zero/maxpool2d_zero.cc
  # Memory-bound: a reference and one portable twin, no ISA builds (see strided_copy.h).
  strided_copy/strided_copy_ref.cc
  strided_copy/strided_copy_scalar.cc
)

foreach(op IN LISTS EGP_KERNEL_OPS)
  target_sources(egp_kernels PRIVATE ${op}/${op}_ref.cc ${op}/${op}_scalar.cc)
  if(EGP_KERNELS_ARCH STREQUAL "x86_64")
    target_sources(egp_kernels PRIVATE ${op}/${op}_avx2.cc ${op}/${op}_avx512.cc)
    if(MSVC)
      set_source_files_properties(${op}/${op}_avx2.cc PROPERTIES COMPILE_OPTIONS "/arch:AVX2")
      set_source_files_properties(${op}/${op}_avx512.cc PROPERTIES COMPILE_OPTIONS "/arch:AVX512")
    else()
      set_source_files_properties(${op}/${op}_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
      set_source_files_properties(${op}/${op}_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
    endif()
  elseif(EGP_KERNELS_ARCH STREQUAL "aarch64")
    # Advanced SIMD is baseline on aarch64: no flags. The fp16 twins use the ARMv8.2 FP16
    # arithmetic instructions: only those files get them, and they only run where
    # fp16_arithmetic_available() (kernel_table.cc picks them at run time).
    target_sources(egp_kernels PRIVATE ${op}/${op}_neon.cc ${op}/${op}_f16_neon.cc)
    set_source_files_properties(${op}/${op}_f16_neon.cc PROPERTIES COMPILE_OPTIONS "-march=armv8.2-a+fp16")
  endif()
endforeach()

target_compile_definitions(egp_kernels PRIVATE
  EGP_KERNELS_X86=$<STREQUAL:${EGP_KERNELS_ARCH},x86_64>
  EGP_KERNELS_NEON=$<STREQUAL:${EGP_KERNELS_ARCH},aarch64>
)
target_link_libraries(egp_kernels PUBLIC egp_options PRIVATE egp::cpuinfo)
