#include "tests/support/egp_reference_executor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "runtime/format/file_header.h"

namespace egp::test {
namespace {

double activate(double x, fb::Activation a) {
  switch (a) {
    case fb::Activation::NONE: return x;
    case fb::Activation::RELU: return x > 0 ? x : 0;
    case fb::Activation::SIGMOID: return 1.0 / (1.0 + std::exp(-x));
    case fb::Activation::SWISH: return x / (1.0 + std::exp(-x));
  }
  return x;
}

// NHWC dimensions of a 4-D tensor.
struct Dims {
  int64_t n, h, w, c;
};

// TF-style SAME padding of one axis (begin), as the network's F.pad computes it.
int64_t same_pad_begin(int64_t size, int64_t kernel, int64_t stride) {
  const int64_t out = (size + stride - 1) / stride;
  const int64_t total = std::max<int64_t>((out - 1) * stride - size + kernel, 0);
  return total / 2;
}

Status bad(const std::string& what) { return invalid_model("reference executor: " + what); }

// Calls f(source index, destination index) for every element of a Copy piece.
template <class F>
void for_each_copy_index(const fb::CopyPiece& p, F&& f) {
  const int rank = static_cast<int>(p.dims()->size());
  int64_t total = 1;
  for (int d = 0; d < rank; ++d) total *= p.dims()->Get(d);
  for (int64_t flat = 0; flat < total; ++flat) {
    int64_t rest = flat, src = p.src_offset(), dst = p.dst_offset();
    for (int d = rank - 1; d >= 0; --d) {
      const int64_t i = rest % p.dims()->Get(d);
      rest /= p.dims()->Get(d);
      src += i * p.src_strides()->Get(d);
      dst += i * p.dst_strides()->Get(d);
    }
    f(src, dst);
  }
}

}  // namespace

Status ReferenceExecutor::load_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return io_error("cannot open '" + path + "'");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  return load_bytes(std::move(bytes));
}

Status ReferenceExecutor::load_bytes(std::vector<uint8_t> bytes) {
  bytes_ = std::move(bytes);
  FileHeader h;
  if (!decode_file_header(bytes_.data(), bytes_.size(), &h)) return bad("no EGOPOSE header");
  if (h.header_size != kFileHeaderSize || h.schema_version > kSchemaVersion) return bad("header size/version");
  if (h.graph_offset < kFileHeaderSize || h.graph_offset % 8 != 0 || h.graph_size > bytes_.size() ||
      h.graph_offset > bytes_.size() - h.graph_size) {
    return bad("graph outside the file");
  }
  if (h.weights_offset % kWeightsAlignment != 0 || h.weights_offset < h.graph_offset + h.graph_size ||
      h.weights_size > bytes_.size() || h.weights_offset > bytes_.size() - h.weights_size) {
    return bad("weights segment outside the file or misaligned");
  }
  flatbuffers::Verifier verifier(bytes_.data() + h.graph_offset, h.graph_size);
  if (!fb::VerifyModelBuffer(verifier)) return bad("flatbuffer verification failed");
  model_ = fb::GetModel(bytes_.data() + h.graph_offset);
  weights_ = bytes_.data() + h.weights_offset;
  weights_size_ = h.weights_size;
  return validate();
}

Status ReferenceExecutor::validate() {
  const auto* tensors = model_->tensors();
  const auto* buffers = model_->buffers();
  const auto* ops = model_->ops();
  if (!tensors || !ops || !model_->inputs() || !model_->outputs()) return bad("missing tables");
  const int nt = static_cast<int>(tensors->size());
  if (model_->inputs()->size() != 1) return bad("expected one graph input");
  auto valid_tensor = [&](int t) { return t >= 0 && t < nt; };
  for (int t = 0; t < nt; ++t) {
    const fb::Tensor* x = tensors->Get(t);
    if (!x->shape()) return bad("tensor without shape");
    for (int d : *x->shape()) {
      if (d <= 0) return bad("non-positive dimension in tensor " + std::to_string(t));
    }
    if (x->view_of() >= 0) {
      if (!valid_tensor(x->view_of()) || tensors->Get(x->view_of())->view_of() >= 0) return bad("bad view_of");
      if (x->view_offset() < 0 || x->view_offset() + numel(t) > numel(x->view_of())) return bad("view out of range");
    }
  }
  if (buffers) {
    for (const fb::Buffer* b : *buffers) {
      if (b->offset() % kWeightsAlignment != 0 || b->size() % 4 != 0 || b->offset() > weights_size_ ||
          b->size() > weights_size_ - b->offset()) {
        return bad("buffer outside the weights segment");
      }
      if (b->dtype() != fb::DataType::FLOAT32) return bad("only float32 buffers");
    }
  }
  const int nb = buffers ? static_cast<int>(buffers->size()) : 0;
  auto buffer_floats = [&](int b) -> int64_t { return b >= 0 && b < nb ? static_cast<int64_t>(buffers->Get(b)->size() / 4) : -1; };
  for (int i = 0; i < static_cast<int>(ops->size()); ++i) {
    const fb::Op* op = ops->Get(i);
    if (!op->inputs() || !op->outputs() || op->outputs()->size() != 1) return bad("op " + std::to_string(i) + " arity");
    for (int t : *op->inputs()) {
      if (!valid_tensor(t)) return bad("op input index");
    }
    if (!valid_tensor(op->outputs()->Get(0))) return bad("op output index");
    const int out = op->outputs()->Get(0);
    auto in_shape = [&](int k) { return tensors->Get(op->inputs()->Get(k))->shape(); };
    const auto* os = tensors->Get(out)->shape();
    const size_t n_in = op->inputs()->size();
    // Whether the output's height and width are what a window op's (Conv2D, DepthwiseConv2D,
    // MaxPool2D) kernel, stride and pads make of input 0.
    auto window_fits = [&](const auto* p) {
      const int64_t oh = (in_shape(0)->Get(1) + p->pad_top() + p->pad_bottom() - p->kernel_h()) / p->stride_h() + 1;
      const int64_t ow = (in_shape(0)->Get(2) + p->pad_left() + p->pad_right() - p->kernel_w()) / p->stride_w() + 1;
      return os->Get(1) == oh && os->Get(2) == ow;
    };
    switch (op->params_type()) {
      case fb::OpParams::Conv2D: {
        const fb::Conv2D* p = op->params_as_Conv2D();
        if (n_in != 1 || in_shape(0)->size() != 4 || os->size() != 4) return bad("Conv2D shapes");
        const int64_t ci = in_shape(0)->Get(3), co = os->Get(3), g = p->groups();
        if (g < 1 || ci % g || co % g) return bad("Conv2D groups");
        if (buffer_floats(p->weights()) != co * p->kernel_h() * p->kernel_w() * (ci / g)) return bad("Conv2D weights size");
        if (p->bias() >= 0 && buffer_floats(p->bias()) != co) return bad("Conv2D bias size");
        if (p->stride_h() < 1 || p->stride_w() < 1) return bad("stride");
        if (!window_fits(p)) return bad("Conv2D output size");
        break;
      }
      case fb::OpParams::DepthwiseConv2D: {
        const fb::DepthwiseConv2D* p = op->params_as_DepthwiseConv2D();
        if (n_in != 1 || in_shape(0)->size() != 4 || os->size() != 4 || p->multiplier() < 1 ||
            os->Get(3) != int64_t{in_shape(0)->Get(3)} * p->multiplier()) {
          return bad("DepthwiseConv2D shapes");
        }
        if (buffer_floats(p->weights()) != int64_t{p->kernel_h()} * p->kernel_w() * os->Get(3)) return bad("dw weights size");
        if (p->bias() >= 0 && buffer_floats(p->bias()) != os->Get(3)) return bad("dw bias size");
        if (p->stride_h() < 1 || p->stride_w() < 1) return bad("stride");
        if (!window_fits(p)) return bad("DepthwiseConv2D output size");
        break;
      }
      case fb::OpParams::MaxPool2D: {
        const fb::MaxPool2D* p = op->params_as_MaxPool2D();
        if (n_in != 1 || p->stride_h() < 1 || p->stride_w() < 1) return bad("MaxPool2D");
        if (!window_fits(p) || os->Get(3) != in_shape(0)->Get(3)) return bad("MaxPool2D output size");
        break;
      }
      case fb::OpParams::Add:
      case fb::OpParams::Mul:
        if (n_in != 2 || numel(op->inputs()->Get(0)) != numel(out)) return bad("binary op shapes");
        if (numel(op->inputs()->Get(1)) != numel(out) && numel(op->inputs()->Get(1)) != in_shape(0)->Get(3)) {
          return bad("second operand shape");
        }
        if (op->params_type() == fb::OpParams::Add && numel(op->inputs()->Get(1)) != numel(out)) return bad("Add shapes");
        break;
      case fb::OpParams::WeightedSum: {
        const fb::WeightedSum* p = op->params_as_WeightedSum();
        if (!p->weights() || !p->transforms() || p->weights()->size() != n_in || p->transforms()->size() != n_in) {
          return bad("WeightedSum arity");
        }
        for (size_t k = 0; k < n_in; ++k) {
          const auto* s = in_shape(static_cast<int>(k));
          const auto tr = static_cast<fb::FuseInput>(p->transforms()->Get(static_cast<uint32_t>(k)));
          const int64_t f = tr == fb::FuseInput::UPSAMPLE2X ? 2 : 1;
          int64_t h = s->Get(1) * f, w = s->Get(2) * f;
          if (tr == fb::FuseInput::MAXPOOL3X3S2) {
            h = (s->Get(1) + 1) / 2;
            w = (s->Get(2) + 1) / 2;
          }
          if (h != os->Get(1) || w != os->Get(2) || s->Get(3) != os->Get(3)) return bad("WeightedSum input shape");
        }
        break;
      }
      case fb::OpParams::GlobalAveragePool:
      case fb::OpParams::Sigmoid:
      case fb::OpParams::Swish:
      case fb::OpParams::Upsample:
        if (n_in != 1) return bad("unary op arity");
        break;
      case fb::OpParams::Copy: {
        // Every address in range, and every output element written exactly once.
        const auto* pieces = op->params_as_Copy()->pieces();
        if (!pieces) return bad("Copy without pieces");
        std::vector<int> writes(static_cast<size_t>(numel(out)), 0);
        for (const fb::CopyPiece* p : *pieces) {
          if (p->input() < 0 || p->input() >= static_cast<int>(n_in) || !p->dims() || !p->src_strides() ||
              !p->dst_strides() || p->src_strides()->size() != p->dims()->size() ||
              p->dst_strides()->size() != p->dims()->size() || p->dims()->size() == 0 || p->dims()->size() > 6) {
            return bad("Copy piece layout");
          }
          const int64_t in_n = numel(op->inputs()->Get(p->input()));
          bool ok = true;
          for_each_copy_index(*p, [&](int64_t src, int64_t dst) {
            if (src < 0 || src >= in_n || dst < 0 || dst >= numel(out)) {
              ok = false;
            } else {
              ++writes[static_cast<size_t>(dst)];
            }
          });
          if (!ok) return bad("Copy piece outside its tensors");
        }
        for (int w : writes) {
          if (w != 1) return bad("Copy does not write every output element exactly once");
        }
        break;
      }
      default:
        return bad("unknown op type");
    }
  }
  return Status::ok_status();
}

std::vector<int64_t> ReferenceExecutor::input_onnx_shape() const {
  const fb::Tensor* t = model_->tensors()->Get(model_->inputs()->Get(0));
  const auto* s = t->onnx_shape() ? t->onnx_shape() : t->shape();
  return std::vector<int64_t>(s->begin(), s->end());
}

int64_t ReferenceExecutor::numel(int t) const {
  int64_t n = 1;
  for (int d : *model_->tensors()->Get(t)->shape()) n *= d;
  return n;
}

float* ReferenceExecutor::tensor_data(int t) {
  const fb::Tensor* x = model_->tensors()->Get(t);
  if (x->view_of() >= 0) return storage_[x->view_of()].data() + x->view_offset();
  return storage_[t].data();
}

const float* ReferenceExecutor::buffer(int index) const {
  return reinterpret_cast<const float*>(weights_ + model_->buffers()->Get(index)->offset());
}

Status ReferenceExecutor::run(const std::vector<float>& input, std::map<std::string, ReferenceOutput>* outputs,
                              bool input_nhwc) {
  const auto* tensors = model_->tensors();
  storage_.assign(tensors->size(), {});
  for (uint32_t t = 0; t < tensors->size(); ++t) {
    // NaN-filled, so a value read before anything writes it shows up in the comparison.
    if (tensors->Get(t)->view_of() < 0) storage_[t].assign(numel(static_cast<int>(t)), std::numeric_limits<float>::quiet_NaN());
  }
  const int in = model_->inputs()->Get(0);
  const std::vector<int64_t> onnx = input_onnx_shape();
  if (static_cast<int64_t>(input.size()) != numel(in)) return invalid_argument("input size");
  const auto* s = tensors->Get(in)->shape();
  if (s->size() == 4 && onnx.size() == 4 && !input_nhwc) {  // NCHW -> NHWC
    const int64_t h = s->Get(1), w = s->Get(2), c = s->Get(3);
    for (int64_t ch = 0; ch < c; ++ch)
      for (int64_t y = 0; y < h; ++y)
        for (int64_t x = 0; x < w; ++x) tensor_data(in)[(y * w + x) * c + ch] = input[(ch * h + y) * w + x];
  } else {
    std::copy(input.begin(), input.end(), tensor_data(in));
  }
  for (uint32_t i = 0; i < model_->ops()->size(); ++i) EGP_RETURN_IF_ERROR(run_op(static_cast<int>(i)));

  outputs->clear();
  for (int t : *model_->outputs()) {
    const fb::Tensor* x = tensors->Get(t);
    ReferenceOutput out;
    const auto* os = x->onnx_shape() ? x->onnx_shape() : x->shape();
    out.shape.assign(os->begin(), os->end());
    const float* src = tensor_data(t);
    out.data.assign(src, src + numel(t));
    if (x->layout() == fb::Layout::NHWC && x->shape()->size() == 4) {  // NHWC -> NCHW
      const int64_t h = x->shape()->Get(1), w = x->shape()->Get(2), c = x->shape()->Get(3);
      for (int64_t ch = 0; ch < c; ++ch)
        for (int64_t y = 0; y < h; ++y)
          for (int64_t xx = 0; xx < w; ++xx) out.data[(ch * h + y) * w + xx] = src[(y * w + xx) * c + ch];
    }
    (*outputs)[x->name()->str()] = std::move(out);
  }
  return Status::ok_status();
}

Status run_reference_nhwc(const std::vector<uint8_t>& file, const std::vector<float>& input,
                          std::map<std::string, ReferenceOutput>* outputs) {
  ReferenceExecutor executor;
  EGP_RETURN_IF_ERROR(executor.load_bytes(file));
  return executor.run(input, outputs, /*input_nhwc=*/true);
}

Status ReferenceExecutor::run_op(int index) {
  const fb::Op* op = model_->ops()->Get(index);
  const auto* tensors = model_->tensors();
  auto dims = [&](int t) {
    const auto* s = tensors->Get(t)->shape();
    if (s->size() == 4) return Dims{s->Get(0), s->Get(1), s->Get(2), s->Get(3)};
    return Dims{1, 1, 1, numel(t)};
  };
  const int out_t = op->outputs()->Get(0);
  const Dims o = dims(out_t);
  float* out = tensor_data(out_t);
  const int in_t = op->inputs()->Get(0);
  const Dims x = dims(in_t);
  const float* in = tensor_data(in_t);

  switch (op->params_type()) {
    case fb::OpParams::Conv2D: {
      const fb::Conv2D* p = op->params_as_Conv2D();
      const float* w = buffer(p->weights());
      const float* b = p->bias() >= 0 ? buffer(p->bias()) : nullptr;
      const int64_t groups = p->groups(), cig = x.c / groups, cog = o.c / groups;
      const int64_t kh = p->kernel_h(), kw = p->kernel_w();
      for (int64_t oy = 0; oy < o.h; ++oy)
        for (int64_t ox = 0; ox < o.w; ++ox)
          for (int64_t oc = 0; oc < o.c; ++oc) {
            const int64_t g = oc / cog;
            double sum = b ? b[oc] : 0.0;
            for (int64_t ky = 0; ky < kh; ++ky) {
              const int64_t iy = oy * p->stride_h() - p->pad_top() + ky;
              if (iy < 0 || iy >= x.h) continue;  // zero padding
              for (int64_t kx = 0; kx < kw; ++kx) {
                const int64_t ix = ox * p->stride_w() - p->pad_left() + kx;
                if (ix < 0 || ix >= x.w) continue;
                const float* xin = in + (iy * x.w + ix) * x.c + g * cig;
                const float* wk = w + ((oc * kh + ky) * kw + kx) * cig;
                for (int64_t ic = 0; ic < cig; ++ic) sum += static_cast<double>(xin[ic]) * wk[ic];
              }
            }
            out[(oy * o.w + ox) * o.c + oc] = static_cast<float>(activate(sum, p->activation()));
          }
      return Status::ok_status();
    }
    case fb::OpParams::DepthwiseConv2D: {
      const fb::DepthwiseConv2D* p = op->params_as_DepthwiseConv2D();
      const float* w = buffer(p->weights());
      const float* b = p->bias() >= 0 ? buffer(p->bias()) : nullptr;
      for (int64_t oy = 0; oy < o.h; ++oy)
        for (int64_t ox = 0; ox < o.w; ++ox)
          for (int64_t c = 0; c < o.c; ++c) {
            double sum = b ? b[c] : 0.0;
            for (int64_t ky = 0; ky < p->kernel_h(); ++ky) {
              const int64_t iy = oy * p->stride_h() - p->pad_top() + ky;
              if (iy < 0 || iy >= x.h) continue;
              for (int64_t kx = 0; kx < p->kernel_w(); ++kx) {
                const int64_t ix = ox * p->stride_w() - p->pad_left() + kx;
                if (ix < 0 || ix >= x.w) continue;
                // Blocked channels: output c reads input channel c % C.
                sum += static_cast<double>(in[(iy * x.w + ix) * x.c + c % x.c]) * w[(ky * p->kernel_w() + kx) * o.c + c];
              }
            }
            out[(oy * o.w + ox) * o.c + c] = static_cast<float>(activate(sum, p->activation()));
          }
      return Status::ok_status();
    }
    case fb::OpParams::MaxPool2D: {
      const fb::MaxPool2D* p = op->params_as_MaxPool2D();
      const bool zero = p->pad_value() == fb::PadValue::ZERO;
      for (int64_t oy = 0; oy < o.h; ++oy)
        for (int64_t ox = 0; ox < o.w; ++ox)
          for (int64_t c = 0; c < o.c; ++c) {
            float m = -std::numeric_limits<float>::infinity();
            for (int64_t ky = 0; ky < p->kernel_h(); ++ky)
              for (int64_t kx = 0; kx < p->kernel_w(); ++kx) {
                const int64_t iy = oy * p->stride_h() - p->pad_top() + ky;
                const int64_t ix = ox * p->stride_w() - p->pad_left() + kx;
                const bool inside = iy >= 0 && iy < x.h && ix >= 0 && ix < x.w;
                if (inside) {
                  m = std::max(m, in[(iy * x.w + ix) * x.c + c]);
                } else if (zero) {
                  m = std::max(m, 0.0f);  // F.pad zeros take part in the max
                }
              }
            out[(oy * o.w + ox) * o.c + c] = m;
          }
      return Status::ok_status();
    }
    case fb::OpParams::GlobalAveragePool:
      for (int64_t c = 0; c < x.c; ++c) {
        double sum = 0.0;
        for (int64_t i = 0; i < x.h * x.w; ++i) sum += in[i * x.c + c];
        out[c] = static_cast<float>(sum / static_cast<double>(x.h * x.w));
      }
      return Status::ok_status();
    case fb::OpParams::Add:
    case fb::OpParams::Mul: {
      const int b_t = op->inputs()->Get(1);
      const float* b = tensor_data(b_t);
      const bool channel = numel(b_t) != numel(out_t);
      const fb::Activation act = op->params_type() == fb::OpParams::Add ? op->params_as_Add()->activation()
                                                                         : fb::Activation::NONE;
      for (int64_t i = 0; i < numel(out_t); ++i) {
        const double bv = channel ? b[i % o.c] : b[i];
        const double r = op->params_type() == fb::OpParams::Add ? in[i] + bv : in[i] * bv;
        out[i] = static_cast<float>(activate(r, act));
      }
      return Status::ok_status();
    }
    case fb::OpParams::Sigmoid:
    case fb::OpParams::Swish: {
      const fb::Activation act = op->params_type() == fb::OpParams::Sigmoid ? fb::Activation::SIGMOID : fb::Activation::SWISH;
      for (int64_t i = 0; i < numel(out_t); ++i) out[i] = static_cast<float>(activate(in[i], act));
      return Status::ok_status();
    }
    case fb::OpParams::Upsample: {
      const int64_t s = op->params_as_Upsample()->scale();
      if (s < 1 || o.h != x.h * s || o.w != x.w * s || o.c != x.c) return bad("Upsample shapes");
      for (int64_t y = 0; y < o.h; ++y)
        for (int64_t xx = 0; xx < o.w; ++xx)
          for (int64_t c = 0; c < o.c; ++c) out[(y * o.w + xx) * o.c + c] = in[((y / s) * x.w + xx / s) * x.c + c];
      return Status::ok_status();
    }
    case fb::OpParams::WeightedSum: {
      const fb::WeightedSum* p = op->params_as_WeightedSum();
      std::vector<double> acc(static_cast<size_t>(numel(out_t)), 0.0);
      for (uint32_t k = 0; k < op->inputs()->size(); ++k) {
        const int t = op->inputs()->Get(k);
        const Dims d = dims(t);
        const float* src = tensor_data(t);
        const double weight = p->weights()->Get(k);
        const auto tr = static_cast<fb::FuseInput>(p->transforms()->Get(k));
        const int64_t top = same_pad_begin(d.h, 3, 2), left = same_pad_begin(d.w, 3, 2);
        for (int64_t y = 0; y < o.h; ++y)
          for (int64_t xx = 0; xx < o.w; ++xx)
            for (int64_t c = 0; c < o.c; ++c) {
              double v;
              if (tr == fb::FuseInput::UPSAMPLE2X) {
                v = src[((y / 2) * d.w + xx / 2) * d.c + c];
              } else if (tr == fb::FuseInput::MAXPOOL3X3S2) {
                float m = -std::numeric_limits<float>::infinity();
                for (int64_t ky = 0; ky < 3; ++ky)
                  for (int64_t kx = 0; kx < 3; ++kx) {
                    const int64_t iy = y * 2 - top + ky, ix = xx * 2 - left + kx;
                    const bool inside = iy >= 0 && iy < d.h && ix >= 0 && ix < d.w;
                    m = std::max(m, inside ? src[(iy * d.w + ix) * d.c + c] : 0.0f);  // zero padding
                  }
                v = m;
              } else {
                v = src[(y * o.w + xx) * o.c + c];
              }
              acc[static_cast<size_t>((y * o.w + xx) * o.c + c)] += weight * v;
            }
      }
      for (size_t i = 0; i < acc.size(); ++i) out[i] = static_cast<float>(activate(acc[i], p->activation()));
      return Status::ok_status();
    }
    case fb::OpParams::Copy:
      for (const fb::CopyPiece* p : *op->params_as_Copy()->pieces()) {
        const float* src = tensor_data(op->inputs()->Get(p->input()));
        for_each_copy_index(*p, [&](int64_t s, int64_t d) { out[d] = src[s]; });
      }
      return Status::ok_status();
    default:
      return bad("unknown op type");
  }
}

}  // namespace egp::test
