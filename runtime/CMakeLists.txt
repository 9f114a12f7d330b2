# The .egp format: the flatbuffers schema compiled by flatc into runtime/format/egp_generated.h.
set(EGP_SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/format/egp.fbs)
set(EGP_SCHEMA_HEADER ${PROJECT_BINARY_DIR}/runtime/format/egp_generated.h)
add_custom_command(
  OUTPUT ${EGP_SCHEMA_HEADER}
  COMMAND ${EGP_FLATC} --cpp --scoped-enums -o ${PROJECT_BINARY_DIR}/runtime/format ${EGP_SCHEMA}
  DEPENDS ${EGP_SCHEMA}
  COMMENT "flatc: egp.fbs")
add_custom_target(egp_schema DEPENDS ${EGP_SCHEMA_HEADER})

add_library(egp_format INTERFACE)
add_dependencies(egp_format egp_schema)
target_link_libraries(egp_format INTERFACE egp_options flatbuffers::flatbuffers)

# The on-device executor: load (Model), prepare and run (Session).
add_library(egp_runtime STATIC
  mapped_file.cc
  model.cc
  model_checks.cc
  model_checks_weights.cc
  model_checks_writes.cc
  output_name.cc
  memory_planner.cc
  arena_plan.cc
  op_cost.cc
  op_schedule.cc
  writer_aware_planner.cc
  page_memory.cc
  xnnpack_setup.cc
  session.cc
  precision.cc
  half_boundary.cc
  core_count.cc
  thread_choice.cc
  ops/prepared_op.cc
  ops/op_factories.cc
  ops/activation_pass.cc
  ops/xnn_convolution.cc
  ops/output_convolution_f32.cc
  ops/pooling_ops.cc
  ops/upsample_op.cc
  ops/elementwise_ops.cc
  ops/weighted_sum_op.cc
  ops/copy_op.cc)
target_link_libraries(egp_runtime PUBLIC egp_options egp_format egp_base egp_kernels egp::xnnpack egp::pthreadpool
                      PRIVATE Threads::Threads)
if(EGP_WINDOWS_APP)
  # VirtualAllocFromApp (page_memory.cc) is in the memory API set an app links through
  # WindowsApp.lib, not in mingw-w64's kernel32 import library.
  target_link_libraries(egp_runtime PRIVATE api-ms-win-core-memory-l1-1-3)
endif()
