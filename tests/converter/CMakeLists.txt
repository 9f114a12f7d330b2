# Converter tests: pass unit tests on tiny torch exports (generated here by make_pass_models.py),
# the rejection paths, and the full network against PyTorch through the reference executor.
set(EGP_PASS_MODELS_DIR ${CMAKE_CURRENT_BINARY_DIR}/pass_models)
add_custom_command(
  OUTPUT ${EGP_PASS_MODELS_DIR}/pass_models.stamp
  COMMAND ${EGP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_pass_models.py ${EGP_PASS_MODELS_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_pass_models.py
  COMMENT "make_pass_models.py: tiny ONNX models for the converter pass tests")
add_custom_target(egp_pass_models DEPENDS ${EGP_PASS_MODELS_DIR}/pass_models.stamp)

egp_add_test_binary(egp_converter_tests
  converter_test_util.cc
  graph_builder.cc
  import_test.cc
  fold_passes_test.cc
  fuse_passes_test.cc
  head_passes_test.cc
  lowering_passes_test.cc
  emit_test.cc
  tiny_parity_test.cc
  data_movement_test.cc
  reject_test.cc
  gate_test.cc
  network_test.cc)
# onnx_proto: tests that edit an export (a NaN weight) before converting it.
target_link_libraries(egp_converter_tests PRIVATE egp_converter egp_convert_command egp_cli_support egp_base onnx_proto protobuf::libprotobuf)
target_compile_definitions(egp_converter_tests PRIVATE EGP_PASS_MODELS_DIR="${EGP_PASS_MODELS_DIR}")
add_dependencies(egp_converter_tests egp_pass_models)

# `egopose convert` errors: exit 1 with a message naming the input (2 for a wrong command line).
egp_add_cli_test(NAME cli_convert_input_directory EXIT 1 SECONDS 5
  COMMAND convert ${CMAKE_CURRENT_BINARY_DIR} -o ${CMAKE_CURRENT_BINARY_DIR}/never.egp MATCH "is a directory")
egp_add_cli_test(NAME cli_convert_kernel_zero EXIT 1 SECONDS 10
  COMMAND convert ${EGP_PASS_MODELS_DIR}/conv_kernel_zero.onnx -o ${CMAKE_CURRENT_BINARY_DIR}/never.egp
  MATCH "conv_kernel_zero.onnx: the converted graph fails the runtime's load checks, nothing written: .*kernel 0x0")
egp_add_cli_test(NAME cli_convert_usage EXIT 2 COMMAND convert MATCH "no model given")
egp_add_cli_test(NAME cli_convert_precision_usage EXIT 2 COMMAND convert model.onnx --precision fp8
  MATCH "--precision must be fp32 or fp16, got 'fp8'")
egp_add_cli_test(NAME cli_convert_fp16 EXIT 0 SECONDS 30
  COMMAND convert ${EGP_PASS_MODELS_DIR}/conv_swish_op9.onnx --precision fp16 -o ${CMAKE_CURRENT_BINARY_DIR}/conv_swish_fp16.egp
  MATCH "fp16 weights [0-9,]+ in [0-9]+ buffers")
