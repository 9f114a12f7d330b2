// The runtime's op list: schema params type -> factory. One line per op type in egp.fbs; the
// static_assert in op_factories.cc fails when the schema gains a type this list lacks.
EGP_OP(Conv2D, create_conv2d_op)
EGP_OP(DepthwiseConv2D, create_depthwise_conv2d_op)
EGP_OP(MaxPool2D, create_max_pool2d_op)
EGP_OP(GlobalAveragePool, create_global_average_pool_op)
EGP_OP(Add, create_add_op)
EGP_OP(Mul, create_mul_op)
EGP_OP(Sigmoid, create_sigmoid_op)
EGP_OP(Swish, create_swish_op)
EGP_OP(Upsample, create_upsample_op)
EGP_OP(WeightedSum, create_weighted_sum_op)
EGP_OP(Copy, create_copy_op)
