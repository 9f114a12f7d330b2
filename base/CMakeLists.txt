# The layer under everything: Status (how every fallible call reports failure), the guarded
# whole-file read every input path goes through, the atomic whole-file write, and the
# header-only IEEE half codec (half_float.h) the kernels, the runtime and the converter share.
# It includes nothing of the project's above it.
add_library(egp_base STATIC status.cc read_file.cc write_file.cc)
target_link_libraries(egp_base PUBLIC egp_options)
