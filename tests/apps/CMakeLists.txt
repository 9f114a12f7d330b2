# The egopose command (apps/egopose): its pose pictures, and every subcommand's exit codes and
# messages on the test network and frame that tests/platform's fixture writes (platform_inputs,
# into EGP_PLATFORM_INPUTS), and on the bad inputs written here.

# The pose pictures (where OpenCV is: not in the Windows cross builds).
if(TARGET egp_overlay)
  egp_add_test_binary(egp_overlay_tests overlay_test.cc)
  target_link_libraries(egp_overlay_tests PRIVATE egp_overlay)
endif()

# The CLI: egopose estimate on the test network and frame, and its errors. Each test checks the
# exit code and the message (egp_add_cli_test in tests/CMakeLists.txt).
set(I ${EGP_PLATFORM_INPUTS})
set(EGP_EST estimate ${I}/pose_test_graph.egp --frame ${I}/frame_896x504.nv12 --format nv12 --height 504)
egp_add_cli_test(NAME cli_estimate_json EXIT 0 FIXTURES platform_inputs
  COMMAND ${EGP_EST} --width 896 --json --camera ${I}/camera_params_hololens2.txt
  MATCH "\"score\": [0-9.e-]+,.*\"rotation\": \\[.*\"translation\": \\[.*\"box\": \\[.*\"hand\": \\[\\[.*\"timing_ms\": {\"pre\": [0-9.e-]+, \"inference\": [0-9.e-]+, \"post\": [0-9.e-]+}")
egp_add_cli_test(NAME cli_estimate_text_original EXIT 0 FIXTURES platform_inputs
  COMMAND ${EGP_EST} --width 896 --original MATCH "crop +128 x 128 at \\(384, 188\\)")
egp_add_cli_test(NAME cli_estimate_wrong_size EXIT 1 FIXTURES platform_inputs COMMAND ${EGP_EST} --width 640
  MATCH "frame_896x504.nv12' has 677376 bytes, more than the 483840 .*a 640x504 nv12 frame has 483840")
egp_add_cli_test(NAME cli_estimate_odd_nv12 EXIT 1 FIXTURES platform_inputs COMMAND ${EGP_EST} --width 895
  MATCH "even width and height")
egp_add_cli_test(NAME cli_estimate_camera_missing EXIT 1 FIXTURES platform_inputs
  COMMAND ${EGP_EST} --width 896 --camera ${I}/camera_params_missing.txt
  MATCH "camera_params_missing.txt: 3 values. .* py is missing")
egp_add_cli_test(NAME cli_estimate_camera_nan EXIT 1 FIXTURES platform_inputs
  COMMAND ${EGP_EST} --width 896 --camera ${I}/camera_params_nan.txt MATCH "fy is not finite")
egp_add_cli_test(NAME cli_estimate_bad_model EXIT 1 FIXTURES platform_inputs
  COMMAND estimate ${I}/pose_test_graph_short_head.egp --frame ${I}/frame_896x504.nv12 --format nv12 --width 896 --height 504
  MATCH "output 'regression' has shape \\(1,3060,4\\)")
egp_add_cli_test(NAME cli_estimate_usage EXIT 2 COMMAND estimate model.egp --frame f.nv12 --bogus
  MATCH "unknown option '--bogus'")
egp_add_cli_test(NAME cli_run_usage EXIT 2 COMMAND run model.egp MATCH "usage: egopose run")

# One convention for every subcommand: --help (or -h) prints its usage to stdout with exit 0, a
# wrong command line exits 2, and --version names the version and commit.
set(cli_commands run bench estimate demo)
if(EGP_BUILD_CONVERTER)
  list(APPEND cli_commands convert)
endif()
foreach(command IN LISTS cli_commands)
  egp_add_cli_test(NAME cli_help_${command} EXIT 0 COMMAND ${command} --help MATCH "^usage: egopose ${command} .*Exit codes: 0 ok")
  egp_add_cli_test(NAME cli_h_${command} EXIT 0 COMMAND ${command} -h MATCH "^usage: egopose ${command} ")
  egp_add_cli_test(NAME cli_unknown_option_${command} EXIT 2 COMMAND ${command} --no-such-option
    MATCH "egopose ${command}: unknown option '--no-such-option'.*usage: egopose ${command}")
endforeach()
egp_add_cli_test(NAME cli_version EXIT 0 COMMAND --version MATCH "^egopose [0-9]+\\.[0-9]+\\.[0-9]+ \\(git ([0-9a-f]+|unknown)\\)")
egp_add_cli_test(NAME cli_run_help_outputs EXIT 0 COMMAND run --help
  MATCH "regression +\\(1,N,4\\).*classification +\\(1,N,1\\).*rotation +\\(1,N,3\\).*translation_raw +\\(1,N,3\\).*hand +\\(1,N,63\\)")

# Pictures: the overlay of a raw frame as PNG, then that PNG as the frame (--format auto).
if(TARGET egp_overlay)
  egp_add_cli_test(NAME cli_estimate_overlay EXIT 0 SECONDS 60 FIXTURES platform_inputs
    COMMAND ${EGP_EST} --width 896 --overlay ${CMAKE_CURRENT_BINARY_DIR}/estimate_overlay.png
    MATCH "overlay +wrote .*estimate_overlay.png")
  set_tests_properties(cli_estimate_overlay PROPERTIES FIXTURES_SETUP estimate_overlay)
  egp_add_cli_test(NAME cli_estimate_png_frame EXIT 0 SECONDS 60 FIXTURES platform_inputs estimate_overlay
    COMMAND estimate ${I}/pose_test_graph.egp --frame ${CMAKE_CURRENT_BINARY_DIR}/estimate_overlay.png --json
    MATCH "\"crop\": \\[[0-9]+, [0-9]+, 367\\]")
  egp_add_cli_test(NAME cli_estimate_raw_needs_format EXIT 2 FIXTURES platform_inputs
    COMMAND estimate ${I}/pose_test_graph.egp --frame ${I}/frame_896x504.nv12 --width 896 --height 504
    MATCH "needs --format nv12")
  egp_add_cli_test(NAME cli_estimate_bad_image EXIT 1 FIXTURES platform_inputs
    COMMAND estimate ${I}/pose_test_graph.egp --frame ${I}/camera_params_nan.txt --format png
    MATCH "camera_params_nan.txt': it is neither a PNG nor a JPEG file")
endif()

# Bad inputs (write_bad_inputs.cc): each fails with exit 1 and a message naming the file or the
# value, well within SECONDS (a hang or an unbounded read would time out or abort).
add_executable(egp_write_bad_inputs write_bad_inputs.cc ../support/egp_builder.cc ../support/tiny_graphs.cc)
target_link_libraries(egp_write_bad_inputs PRIVATE egp_options egp_format)
set(B ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
add_test(NAME platform_bad_inputs COMMAND egp_write_bad_inputs ${B})
set_tests_properties(platform_bad_inputs PROPERTIES FIXTURES_SETUP bad_inputs)
set(EGP_RUN run ${I}/pose_test_graph.egp --output-dir ${CMAKE_CURRENT_BINARY_DIR}/run_out --input)
egp_add_cli_test(NAME cli_run_input_directory EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND ${EGP_RUN} ${B}/a_directory MATCH "a_directory' is a directory")
egp_add_cli_test(NAME cli_estimate_frame_directory EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND ${EGP_EST} --width 896 --frame ${B}/a_directory MATCH "frame file '[^']*a_directory' is a directory")
# Devices and FIFOs: POSIX only. Windows has no /dev and no FIFOs (write_bad_inputs makes none
# there), and its device names (NUL) cannot be checked under wine, whose C runtime cannot stat them.
if(NOT WIN32)
  egp_add_cli_test(NAME cli_estimate_frame_dev_zero EXIT 1 SECONDS 5 FIXTURES platform_inputs
    COMMAND ${EGP_EST} --width 896 --frame /dev/zero MATCH "frame file '/dev/zero' is not a regular file")
  egp_add_cli_test(NAME cli_estimate_camera_dev_zero EXIT 1 SECONDS 5 FIXTURES platform_inputs
    COMMAND ${EGP_EST} --width 896 --camera /dev/zero MATCH "camera file '/dev/zero' is not a regular file")
  egp_add_cli_test(NAME cli_run_model_fifo EXIT 1 SECONDS 5 FIXTURES bad_inputs
    COMMAND run ${B}/model.fifo --input ${B}/all_nan.npy --output-dir ${CMAKE_CURRENT_BINARY_DIR}/run_out
    MATCH "model file '[^']*model.fifo' is a FIFO")
  egp_add_cli_test(NAME cli_estimate_model_fifo EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
    COMMAND estimate ${B}/model.fifo --frame ${I}/frame_896x504.nv12 --format nv12 --width 896 --height 504
    MATCH "model file '[^']*model.fifo' is a FIFO")
else()
  egp_test_not_run("cli_estimate_frame_dev_zero, cli_estimate_camera_dev_zero, cli_run_model_fifo, cli_estimate_model_fifo"
                   "Windows has no /dev and no FIFOs")
endif()
# The model is mapped, not read (on Windows through CreateFile2, which alone would only say
# "access denied"): a directory is still named as one.
egp_add_cli_test(NAME cli_run_model_directory EXIT 1 SECONDS 5 FIXTURES bad_inputs
  COMMAND run ${B}/a_directory --input ${B}/all_nan.npy --output-dir ${CMAKE_CURRENT_BINARY_DIR}/run_out
  MATCH "model file '[^']*a_directory' is a directory")
egp_add_cli_test(NAME cli_run_npy_shape_overflow EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND ${EGP_RUN} ${B}/shape_overflow.npy MATCH "shape_overflow.npy: shape .* has more elements than fit in 64 bits")
foreach(kind nan inf neg_inf)
  egp_add_cli_test(NAME cli_run_all_${kind}_input EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
    COMMAND ${EGP_RUN} ${B}/all_${kind}.npy MATCH "all_${kind}.npy: element 0 is -?(nan|inf). .*finite inputs only")
endforeach()
egp_add_cli_test(NAME cli_estimate_camera_huge_fx EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND ${EGP_EST} --width 896 --camera ${B}/camera_huge_fx.txt MATCH "camera_huge_fx.txt: camera: focal length fx 1e\\+308 is outside the sane range")
egp_add_cli_test(NAME cli_estimate_camera_huge_cx EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND ${EGP_EST} --width 896 --camera ${B}/camera_huge_cx.txt MATCH "camera_huge_cx.txt: camera: px 1e\\+300 is outside the sane range")
egp_add_cli_test(NAME cli_estimate_unnamed_output EXIT 1 SECONDS 5 FIXTURES platform_inputs bad_inputs
  COMMAND estimate ${B}/unnamed_output.egp --frame ${I}/frame_896x504.nv12 --format nv12 --width 896 --height 504
  MATCH "unnamed_output.egp: graph output 0 \\(tensor 1\\) has no name")
# Models that lie to the loader (write_bad_inputs.cc): `run` refuses them before writing anything.
set(run_lies --input ${B}/ones.npy --output-dir ${CMAKE_CURRENT_BINARY_DIR}/run_lies/out)
egp_add_cli_test(NAME cli_run_escaped_output_name EXIT 1 SECONDS 5 FIXTURES bad_inputs
  COMMAND run ${B}/escaped_output.egp ${run_lies} MATCH "escaped_output.egp: graph output 0 .*'../../escaped_feat5' holds '/'")
egp_add_cli_test(NAME cli_run_onnx_shape_overrun EXIT 1 SECONDS 5 FIXTURES bad_inputs
  COMMAND run ${B}/onnx_shape_overrun.egp ${run_lies} MATCH "'feat5': onnx_shape holds 17408 elements, its shape \\[1,4,4,3\\] 48")
egp_add_cli_test(NAME cli_run_nan_weight EXIT 1 SECONDS 5 FIXTURES bad_inputs
  COMMAND run ${B}/nan_weight.egp ${run_lies} MATCH "nan_weight.egp: buffer 0: FLOAT32 element 8 is NaN")

# bench reports the ISA in use (EGP_FORCE_ISA picks the scalar kernels here) and times ops only
# when asked: without --profile the JSON ends after "isa", with it every op type has a time.
egp_add_cli_test(NAME cli_bench_forced_isa EXIT 0 FIXTURES platform_inputs ENVIRONMENT EGP_FORCE_ISA=scalar
  COMMAND bench ${I}/pose_test_graph.egp --runs 2 MATCH "ops, isa scalar, [0-9]+ thread")
egp_add_cli_test(NAME cli_bench_json_without_profile EXIT 0 FIXTURES platform_inputs ENVIRONMENT EGP_FORCE_ISA=scalar
  COMMAND bench ${I}/pose_test_graph.egp --runs 2 --json MATCH "\"isa\": \"scalar\", \"precision\": \"fp32\", \"abandoned_frames\": [0-9]+}")
# --alternate: frames on 2 threads and 1 in turn, each count's median and their ratio; it needs
# 2 threads and excludes --fixed-threads.
egp_add_cli_test(NAME cli_bench_alternate EXIT 0 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --threads 2 --alternate --runs 6
  MATCH "frames on 2 threads: 3 frames, 1 thread: 3 frames.*alternated: 2 threads median [0-9.]+ ms .*ratio 2T/1T: [0-9.]+ of the medians, [0-9.]+ median over 3 adjacent pairs")
egp_add_cli_test(NAME cli_bench_alternate_json EXIT 0 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --threads 2 --alternate --runs 4 --json
  MATCH "\"alternate\": {\"many_median_ms\": [0-9.]+, .*\"median_pair_ratio\": [0-9.]+, \"pairs\": 2}")
egp_add_cli_test(NAME cli_bench_alternate_one_thread EXIT 1 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --threads 1 --alternate --runs 2
  MATCH "--alternate needs at least 2 threads. the session has 1")
egp_add_cli_test(NAME cli_bench_alternate_fixed EXIT 2 COMMAND bench model.egp --alternate --fixed-threads
  MATCH "--alternate and --fixed-threads exclude each other")
# --precision: a wrong value is a usage error; fp16 arithmetic on a CPU without it (this x86-64
# host) is a clear failure, fp32 runs (auto is fp32 for a file with fp32 weights everywhere).
egp_add_cli_test(NAME cli_bench_precision_usage EXIT 2 COMMAND bench model.egp --precision half
  MATCH "--precision must be auto, fp32 or fp16, got 'half'")
egp_add_cli_test(NAME cli_bench_precision_fp32 EXIT 0 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --runs 2 --precision fp32 MATCH "thread\\(s\\), fp32")
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  egp_add_cli_test(NAME cli_run_precision_fp16_unsupported EXIT 1 FIXTURES platform_inputs
    COMMAND run ${I}/pose_test_graph.egp --input ${I}/missing.npy --output-dir ${CMAKE_CURRENT_BINARY_DIR}/never
            --precision fp16
    MATCH "precision fp16: this CPU has no FP16 arithmetic")
endif()
# --input times the network on a given tensor (the peers' input, run_peers.py), checked as run checks it.
# (Three frames of the network: ~10 s under qemu.)
egp_add_cli_test(NAME cli_bench_input EXIT 0 SECONDS 120 FIXTURES real_model
  COMMAND bench ${EGP_REAL_MODEL} --runs 1 --input ${EGP_MODELS_DIR}/egopose_op9_256.input.npy
  MATCH "median [0-9.]+ ms  min [0-9.]+ ms  max [0-9.]+ ms  over 1 runs")
egp_add_cli_test(NAME cli_bench_input_nan EXIT 1 FIXTURES platform_inputs bad_inputs
  COMMAND bench ${I}/pose_test_graph.egp --runs 2 --input ${B}/all_nan.npy
  MATCH "egopose bench: .*all_nan.npy: element 0 is -?nan. egopose takes finite inputs only")
# With 2 threads the profile also says which ops run as chains and what the arena plan writes over
# another thread's bytes.
egp_add_cli_test(NAME cli_bench_profile_threads EXIT 0 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --threads 2 --fixed-threads --runs 2 --profile
  MATCH "chains side by side: [0-9]+ ops in [0-9]+ chains.writes over another thread's bytes \\(planned\\): [0-9.]+ MB per frame, [0-9.]+ MB under the size-ordered plan")
egp_add_cli_test(NAME cli_bench_json_profile EXIT 0 FIXTURES platform_inputs
  COMMAND bench ${I}/pose_test_graph.egp --runs 2 --json --profile
  MATCH "\"profile_ms_per_run\": {\"[A-Za-z0-9]+\": (0\\.0*[1-9]|[1-9])")

# Output is written whole or the command fails (cli_output_test.sh): standard output into
# /dev/full, pictures and .npy files past a file-size limit (no partial file under its final
# name), truncated or corrupt PNG/JPEG frames. POSIX shells and /dev/full: Linux hosts only.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  set(output_modes stdout-full)
  if(TARGET egp_overlay)
    list(APPEND output_modes file-limit cut-images)
  endif()
  foreach(mode IN LISTS output_modes)
    add_test(NAME cli_output_${mode}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_test.sh ${mode} $<TARGET_FILE:egopose>
                     ${I}/pose_test_graph.egp ${I}/frame_896x504.nv12 ${CMAKE_CURRENT_BINARY_DIR}/cli_output_${mode})
    set_tests_properties(cli_output_${mode} PROPERTIES FIXTURES_REQUIRED platform_inputs TIMEOUT 120)
  endforeach()
endif()
