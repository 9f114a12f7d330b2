# Benchmarks print their figures and their peers' figures from the same run, as ratios.
# bench/peers (ONNX Runtime, PyTorch vs ours) is driven by bench/peers/run_peers.py, not CMake.
add_subdirectory(kernels)
add_subdirectory(threads)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pre/CMakeLists.txt)
  add_subdirectory(pre)
endif()
