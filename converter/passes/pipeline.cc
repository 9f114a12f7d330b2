#include "converter/passes/passes.h"

namespace egp::convert {

const std::vector<Pass>& default_pipeline() {
  // Order matters: BN must fold while the conv is still ONNX; pads fold into lowered convs and
  // pools; swish must exist before the weighted-sum matcher looks for it; the head rewrites need
  // the level convs final (activations fused) and run before the NHWC relayout.
  static const std::vector<Pass> kPipeline = {
      {"fold_constants", fold_constants},
      {"remove_identity", remove_identity},
      {"fold_batch_norm", fold_batch_norm},
      {"lower_layer_ops", lower_layer_ops},
      {"fold_pad_into_conv", fold_pad_into_conv},
      {"fold_pad_into_max_pool", fold_pad_into_max_pool},
      {"fuse_swish", fuse_swish},
      {"fuse_conv_activation", fuse_conv_activation},
      {"fuse_weighted_sum", fuse_weighted_sum},
      {"fuse_classification_sigmoid", fuse_classification_sigmoid},
      {"merge_translation_head", merge_translation_head},
      {"head_output_views", head_output_views},
      // The general path for whatever the fast head paths did not match.
      {"sink_activations", sink_activations},
      {"fuse_conv_activation_again", fuse_conv_activation},
      {"lower_elementwise_ops", lower_elementwise_ops},
      {"lower_data_movement", lower_data_movement},
      {"remove_dead_code", remove_dead_code},
      {"check_lowered", check_lowered},
      {"convert_to_nhwc", convert_to_nhwc},
  };
  return kPipeline;
}

Status run_pipeline(Graph& graph, const std::vector<Pass>& passes, const std::string& stop_after) {
  for (const Pass& pass : passes) {
    Status s = pass.run(graph);
    if (!s.ok()) return Status(s.code(), std::string(pass.name) + ": " + s.message());
    EGP_RETURN_IF_ERROR(graph.sort_topologically());
    if (!stop_after.empty() && stop_after == pass.name) break;
  }
  return Status::ok_status();
}

}  // namespace egp::convert
