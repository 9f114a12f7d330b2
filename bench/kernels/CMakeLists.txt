# Kernel benchmarks (Google Benchmark): ref vs every available ISA on the network's shapes.
find_package(benchmark REQUIRED)

add_executable(egp_kernel_bench kernel_bench.cc)
target_link_libraries(egp_kernel_bench PRIVATE egp_kernels egp_options benchmark::benchmark)
