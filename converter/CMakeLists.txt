# The ONNX -> .egp converter: a workstation tool (libonnx + protobuf), off for device builds.
add_library(egp_converter STATIC
  converter.cc
  ir/tensor_data.cc
  ir/graph.cc
  ir/dump.cc
  onnx/onnx_importer.cc
  onnx/op_helpers.cc
  onnx/shape_inference.cc
  onnx/constant_eval.cc
  passes/pipeline.cc
  passes/pattern_utils.cc
  passes/fold_constants.cc
  passes/remove_identity.cc
  passes/fold_batch_norm.cc
  passes/lower_layer_ops.cc
  passes/fold_pad_into_conv.cc
  passes/fold_pad_into_max_pool.cc
  passes/fuse_swish.cc
  passes/fuse_conv_activation.cc
  passes/fuse_weighted_sum.cc
  passes/fuse_classification_sigmoid.cc
  passes/merge_translation_head.cc
  passes/head_output_views.cc
  passes/sink_activations.cc
  passes/strided_view.cc
  passes/lower_data_movement.cc
  passes/lower_elementwise_ops.cc
  passes/remove_dead_code.cc
  passes/check_lowered.cc
  passes/convert_to_nhwc.cc
  emit/egp_writer.cc
)
target_link_libraries(egp_converter
  PUBLIC egp_options egp_format egp_base
  # egp_runtime for plan_arena: the arena figure printed is the runtime's own plan.
  PRIVATE egp_runtime onnx onnx_proto protobuf::libprotobuf)

