# egp_kernels: the hand-written kernels XNNPACK lacks (swish, sigmoid, add+act, SE gate, global
# average pool, zero-padded max-pool, nearest 2x upsample, the fused BiFPN weighted sum, and the
# strided copy behind data movement). Each op is one source, <op>/<op>.cc, written over the SIMD
# vocabulary (simd/), and compiled once per ISA below; its reference twin <op>/<op>_ref.cc is the
# spec. The run-time tables (kernel_table.cc) are generated from the same two lists.

# Ops: one line each.
set(EGP_KERNEL_OPS
  add
  channel_scale
  global_average_pool
  maxpool2d_zero
  sigmoid
  strided_copy
  swish
  upsample2x_nearest
  weighted_sum
)

# ISAs of this build: name, element type (float / half), Isa enumerator, compile flags.
set(EGP_KERNEL_ISAS)
macro(egp_kernel_isa name element enumerator)
  list(APPEND EGP_KERNEL_ISAS ${name})
  set(EGP_KERNEL_ISA_${name}_ELEMENT ${element})
  set(EGP_KERNEL_ISA_${name}_ENUM ${enumerator})
  set(EGP_KERNEL_ISA_${name}_FLAGS ${ARGN})
endmacro()

egp_kernel_isa(scalar float kScalar)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|x64)$")
  set(EGP_KERNELS_ARCH x86_64)
  if(MSVC)
    egp_kernel_isa(avx2 float kAvx2 /arch:AVX2)
    egp_kernel_isa(avx512 float kAvx512 /arch:AVX512)
  else()
    egp_kernel_isa(avx2 float kAvx2 -mavx2 -mfma)
    egp_kernel_isa(avx512 float kAvx512 -mavx512f -mavx2 -mfma)
  endif()
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(EGP_KERNELS_ARCH aarch64)
  # Advanced SIMD is baseline on aarch64: no flags. The fp16 build uses the ARMv8.2 FP16
  # arithmetic instructions: only its objects get them, and they only run where
  # fp16_arithmetic_available() (kernel_table.cc).
  egp_kernel_isa(neon float kNeon)
  egp_kernel_isa(neon_f16 half kNeon -march=armv8.2-a+fp16)
else()
  set(EGP_KERNELS_ARCH generic)
  message(STATUS "egopose kernels: no SIMD builds for '${CMAKE_SYSTEM_PROCESSOR}', scalar only")
endif()

add_library(egp_kernels STATIC
  isa.cc
  kernel_table.cc
  maxpool2d_zero/maxpool_params.cc
  strided_copy/coalesce_strided_copy.cc
)
foreach(op IN LISTS EGP_KERNEL_OPS)
  target_sources(egp_kernels PRIVATE ${op}/${op}_ref.cc)
endforeach()

# One object library per ISA: every op's source with that ISA's macro and flags, and the lines of
# the generated kernel_list.h that kernel_table.cc expands into declarations and tables.
set(EGP_FLOAT_ISA_LINES "")
set(EGP_HALF_ISA_LINES "")
foreach(isa IN LISTS EGP_KERNEL_ISAS)
  set(objects egp_kernels_${isa})
  add_library(${objects} OBJECT)
  foreach(op IN LISTS EGP_KERNEL_OPS)
    target_sources(${objects} PRIVATE ${op}/${op}.cc)
  endforeach()
  string(TOUPPER ${isa} upper)
  target_compile_definitions(${objects} PRIVATE EGP_SIMD_ISA_${upper}=1)
  target_compile_options(${objects} PRIVATE ${EGP_KERNEL_ISA_${isa}_FLAGS})
  target_link_libraries(${objects} PRIVATE egp_options)
  target_sources(egp_kernels PRIVATE $<TARGET_OBJECTS:${objects}>)
  if(EGP_KERNEL_ISA_${isa}_ELEMENT STREQUAL "half")
    string(APPEND EGP_HALF_ISA_LINES " X(${isa}, ${EGP_KERNEL_ISA_${isa}_ENUM})")
  else()
    string(APPEND EGP_FLOAT_ISA_LINES " X(${isa}, ${EGP_KERNEL_ISA_${isa}_ENUM})")
  endif()
endforeach()
list(JOIN EGP_KERNEL_OPS ", arg) X(" EGP_KERNEL_OP_LINES)
configure_file(kernel_list.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/kernels/kernel_list.h @ONLY)
target_include_directories(egp_kernels PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

target_compile_definitions(egp_kernels PRIVATE
  EGP_KERNELS_X86=$<STREQUAL:${EGP_KERNELS_ARCH},x86_64>
  EGP_KERNELS_NEON=$<STREQUAL:${EGP_KERNELS_ARCH},aarch64>
)
target_link_libraries(egp_kernels PUBLIC egp_options PRIVATE egp::cpuinfo)
