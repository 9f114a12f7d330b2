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
  ../support/egp_reference_executor.cc
  import_test.cc
  fold_passes_test.cc
  fuse_passes_test.cc
  head_passes_test.cc
  lowering_passes_test.cc
  emit_test.cc
  tiny_parity_test.cc
  data_movement_test.cc
  reject_test.cc
  network_test.cc)
target_link_libraries(egp_converter_tests PRIVATE egp_converter egp_platform egp_status)
target_compile_definitions(egp_converter_tests PRIVATE EGP_PASS_MODELS_DIR="${EGP_PASS_MODELS_DIR}")
add_dependencies(egp_converter_tests egp_pass_models)
