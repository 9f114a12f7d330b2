# Kernel tests: every optimized twin against its reference twin, for every ISA the machine has.
# Added by tests/CMakeLists.txt (add_subdirectory(kernels)).
add_executable(egp_kernel_tests
  isa_test.cc
  add_test.cc
  channel_scale_test.cc
  global_average_pool_test.cc
  maxpool2d_zero_test.cc
  logistic_test.cc
  strided_copy_test.cc
  upsample2x_nearest_test.cc
  weighted_sum_test.cc
  f16_kernels_test.cc
)
target_link_libraries(egp_kernel_tests PRIVATE egp_kernels egp_test_support)
egp_discover_tests(egp_kernel_tests TEST_PREFIX "kernels/")

# best_kernel_table() reads EGP_FORCE_ISA once per process: check it in processes of their own.
foreach(forced scalar avx2 avx512 neon bogus)
  add_test(NAME "kernels/best_kernel_table with EGP_FORCE_ISA=${forced}"
           COMMAND egp_kernel_tests "--test-case=isa: best_kernel_table honours EGP_FORCE_ISA")
  set_tests_properties("kernels/best_kernel_table with EGP_FORCE_ISA=${forced}" PROPERTIES ENVIRONMENT "EGP_FORCE_ISA=${forced}")
endforeach()
