# XNNPACK's own operators at 1 and N threads (the floor of the frame's thread scaling);
# thread_choice_bench.py (fixed and adaptive counts, idle and busy) is run by hand.
add_executable(egp_xnn_op_scaling_bench xnn_op_scaling_bench.cc)
target_link_libraries(egp_xnn_op_scaling_bench PRIVATE egp_options egp::xnnpack egp::pthreadpool)
