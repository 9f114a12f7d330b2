# The egopose command (convert, run, bench, estimate, demo): an app on top of the library, the
# runtime and, where it is built, the converter. Nothing below includes a file from here.

# The one argument parser of every egopose subcommand.
add_library(egp_cli_args STATIC cli_args.cc)
target_link_libraries(egp_cli_args PUBLIC egp_options egp_base)

# What the CLI and the tests share: .npy/.npz files, NCHW <-> NHWC at the boundary, and what the
# OS says about the process (bench).
add_library(egp_cli_support STATIC npy_file.cc tensor_layout.cc process_stats.cc)
target_link_libraries(egp_cli_support PUBLIC egp_options egp_base)

# The pose pictures of `estimate --overlay` and `demo --overlay-dir`: OpenCV, so workstation only,
# never in libegopose.
if(TARGET egp::opencv_imgcodecs)
  add_library(egp_overlay STATIC pose_overlay.cc)
  target_link_libraries(egp_overlay PUBLIC egp_engine egp::opencv_imgcodecs)
endif()

# `egopose convert` (the converter tests call it too).
if(EGP_BUILD_CONVERTER)
  add_library(egp_convert_command STATIC convert_command.cc)
  target_link_libraries(egp_convert_command PUBLIC egp_options egp_base PRIVATE egp_converter egp_cli_args)
endif()

add_executable(egopose main.cc run_command.cc network_input.cc bench_command.cc demo_command.cc demo_sequence.cc
               estimate_command.cc overlay_output.cc image_file_check.cc engine_options.cc)
target_link_libraries(egopose PRIVATE egp_cli_args egp_cli_support egp_runtime egp_engine)
target_compile_definitions(egopose PRIVATE EGP_DEFAULT_MODEL_DIR="${EGP_MODELS_DIR}"
                           EGP_VERSION_STRING="${PROJECT_VERSION}" EGP_GIT_HASH="${EGP_GIT_HASH}")
if(TARGET egp_overlay)
  target_link_libraries(egopose PRIVATE egp_overlay)
  target_compile_definitions(egopose PRIVATE EGP_HAVE_OVERLAY=1)
endif()
if(EGP_BUILD_CONVERTER)
  target_link_libraries(egopose PRIVATE egp_convert_command)
  target_compile_definitions(egopose PRIVATE EGP_HAVE_CONVERTER=1)
endif()
# The CLI lands at <build dir>/egopose, where the tests, tools/*.sh and the docs call it.
set_target_properties(egopose PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
include(GNUInstallDirs)
install(TARGETS egopose RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
