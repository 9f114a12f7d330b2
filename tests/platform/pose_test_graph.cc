#include "tests/platform/pose_test_graph.h"

#include "tests/support/egp_builder.h"

namespace egp::test {
namespace {

// Deterministic weights in [-scale, scale].
std::vector<float> weights(size_t n, float scale, uint32_t seed) {
  std::vector<float> v(n);
  uint32_t x = seed * 2654435761u + 12345u;
  for (size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    v[i] = scale * (static_cast<float>(x >> 8) / static_cast<float>(1u << 24) * 2.0f - 1.0f);
  }
  return v;
}

}  // namespace

std::vector<uint8_t> pose_test_graph(const PoseGraphOptions& o) {
  EgpBuilder b;
  const int s = o.input_size;
  const int w = o.non_square ? 2 * s : s;
  constexpr int kChannels = 8;
  const int input = b.add_tensor("input", {1, s, w, 3}, {1, 3, s, w});
  // P3: an 8x8 stride-8 patch embedding.
  int level[5];
  int side[5];
  side[0] = s / 8;
  level[0] = b.add_tensor("p3", {1, side[0], w / 8, kChannels});
  const int stem_w = b.add_buffer(weights(static_cast<size_t>(kChannels) * 8 * 8 * 3, 0.05f, 1));
  const int stem_b = b.add_buffer(weights(kChannels, 0.1f, 2));
  b.add_op(fb::OpParams::Conv2D, fb::CreateConv2D(b.fbb(), 8, 8, 8, 8, 0, 0, 0, 0, 1, stem_w, stem_b).Union(), {input},
           {level[0]}, "stem");
  int wide[5];
  wide[0] = w / 8;
  for (int l = 1; l < 5; ++l) {
    side[l] = side[l - 1] / 2;
    wide[l] = wide[l - 1] / 2 > 0 ? wide[l - 1] / 2 : 1;
    level[l] = b.add_tensor("p" + std::to_string(l + 3), {1, side[l], wide[l], kChannels});
    b.add_op(fb::OpParams::MaxPool2D, fb::CreateMaxPool2D(b.fbb(), 2, 2, 2, 2, 0, 0, 0, 0).Union(), {level[l - 1]},
             {level[l]}, "pool" + std::to_string(l + 3));
  }
  int cells = 0;
  int offset[5];
  for (int l = 0; l < 5; ++l) {
    offset[l] = cells * 9;
    cells += side[l] * wide[l];
  }
  const int n = cells * 9;

  const char* const names[5] = {"regression", "classification", "rotation", "translation_raw", "hand"};
  const int widths[5] = {4, 1, 3, 3, 63};
  std::vector<int32_t> outputs;
  for (int h = 0; h < 5; ++h) {
    if (o.drop_output == names[h]) continue;
    const int k = widths[h];
    const int levels = (o.short_head && h == 0) ? 4 : 5;
    const int rows = (o.short_head && h == 0) ? offset[4] : n;
    const int flat = b.add_tensor(names[h], {1, rows, k}, {1, rows, k});
    outputs.push_back(flat);
    for (int l = 0; l < levels; ++l) {
      const int view = b.add_tensor(std::string(names[h]) + "_p" + std::to_string(l + 3), {1, side[l], wide[l], 9 * k}, {},
                                    flat, static_cast<int64_t>(offset[l]) * k);
      const float scale = h == 4 ? 0.05f : 0.3f;
      const int wt = b.add_buffer(weights(static_cast<size_t>(9 * k) * kChannels, scale, 10 + 5 * h + l));
      std::vector<float> bias = weights(static_cast<size_t>(9 * k), 0.2f, 40 + 5 * h + l);
      if (h == 1)
        for (float& v : bias) v += o.score_bias;
      if (h == 3)  // depth around 0.5 m
        for (int a = 0; a < 9; ++a) bias[static_cast<size_t>(3 * a + 2)] += 0.5f + o.depth_bias;
      if (h == 4)  // joint depth around 0.45 m
        for (int j = 0; j < 9 * 21; ++j) bias[static_cast<size_t>(3 * j + 2)] += 0.45f;
      const int bi = b.add_buffer(bias);
      b.add_op(fb::OpParams::Conv2D,
               fb::CreateConv2D(b.fbb(), 1, 1, 1, 1, 0, 0, 0, 0, 1, wt, bi,
                                h == 1 ? fb::Activation::SIGMOID : fb::Activation::NONE)
                   .Union(),
               {level[l]}, {view}, std::string(names[h]) + "_head" + std::to_string(l + 3));
    }
  }
  return b.finish({input}, outputs);
}

}  // namespace egp::test
