# Pre-processing benchmark: Preprocessor vs its OpenCV twin on camera-sized frames.
find_package(benchmark REQUIRED)
add_executable(egp_pre_bench pre_bench.cc)
target_link_libraries(egp_pre_bench PRIVATE egp_pre egp_pre_opencv_ref benchmark::benchmark)
