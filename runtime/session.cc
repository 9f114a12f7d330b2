#include "runtime/session.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>

#include "kernels/kernel_table.h"
#include "runtime/arena_plan.h"
#include "runtime/core_count.h"
#include "runtime/half_boundary.h"
#include "runtime/op_cost.h"
#include "runtime/page_memory.h"
#include "runtime/ops/op_factories.h"
#include "runtime/ops/prepared_op.h"
#include "runtime/xnnpack_setup.h"

namespace egp {
namespace {

// True when every value is finite: an exponent of all ones is Inf or NaN. Integer bit tests,
// so the loop vectorizes (a float compare chain would not, without -ffast-math).
bool all_finite(const float* v, size_t n) {
  uint32_t bad = 0;
  for (size_t i = 0; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &v[i], sizeof bits);
    bad |= static_cast<uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}

// The error for a non-finite input: how many, and where the first one is (NHWC).
Status non_finite_input(const TensorView& in) {
  size_t first = in.elements, count = 0;
  for (size_t i = 0; i < in.elements; ++i) {
    if (!all_finite(&in.data[i], 1)) {
      if (first == in.elements) first = i;
      ++count;
    }
  }
  const size_t c = static_cast<size_t>(in.shape[3]), w = static_cast<size_t>(in.shape[2]);
  return invalid_argument("input holds " + std::to_string(count) + " non-finite value(s) (NaN or Inf) of " +
                          std::to_string(in.elements) + "; the first is " + std::to_string(in.data[first]) +
                          " at (y " + std::to_string(first / c / w) + ", x " + std::to_string(first / c % w) +
                          ", channel " + std::to_string(first % c) + ")");
}

TensorView make_view(const fb::Tensor& t, float* data) {
  TensorView v;
  v.name = t.name() ? t.name()->str() : std::string();
  for (int32_t d : *t.shape()) v.shape.push_back(d);
  if (t.onnx_shape() && t.onnx_shape()->size() > 0) {
    for (int32_t d : *t.onnx_shape()) v.onnx_shape.push_back(d);
  } else {
    v.onnx_shape = v.shape;
  }
  v.data = data;
  v.elements = 1;
  for (int64_t d : v.shape) v.elements *= static_cast<size_t>(d);
  return v;
}

// The request itself: a thread count in range, a model with one input, output names it has
// (their indices in *wanted; empty for every output).
Status check_request(const Model& model, const SessionOptions& options, std::vector<int>* wanted) {
  if (options.threads < 0 || options.threads > kMaxSessionThreads)
    return invalid_argument("threads must be 0 (automatic) or 1.." + std::to_string(kMaxSessionThreads) + ", got " +
                            std::to_string(options.threads));
  const fb::Model& g = model.graph();
  if (g.inputs()->size() != 1) return unsupported("the model has " + std::to_string(g.inputs()->size()) + " inputs; sessions take exactly one");
  for (const std::string& name : options.outputs) {
    const int i = model.find_output(name);
    if (i < 0) return invalid_argument("the model has no output named '" + name + "'");
    wanted->push_back(i);
  }
  return Status();
}

}  // namespace

int effective_threads(int requested) {
  const int cores = available_cores();
  if (requested <= 0) return cores;
  // The pool's workers spin between ops: a worker without a core of its own stalls every op
  // until the scheduler gets round to it (3 threads on 2 cores were 100x slower than 2).
  return std::min(requested, cores);
}

Session::~Session() {
  ops_.clear();  // operators first: they reference the arena and the pool
  half_boundary_.reset();
  for (pthreadpool_t pool : pools_)
    if (pool) pthreadpool_destroy(pool);
  free_pages(arena_, arena_bytes_);
  free_pages(scratch_, scratch_bytes_);
}

Status Session::create(const Model& model, const SessionOptions& options, std::unique_ptr<Session>* out) {
  std::vector<int> wanted;
  EGP_RETURN_IF_ERROR(check_request(model, options, &wanted));
  Precision precision = Precision::kFp32;
  EGP_RETURN_IF_ERROR(resolve_precision(options.precision, model, &precision));
  EGP_RETURN_IF_ERROR(ensure_xnnpack_initialized());

  std::unique_ptr<Session> s(new Session());
  s->model_ = &model;
  s->precision_ = precision;
  s->profile_ = options.profile;
  EGP_RETURN_IF_ERROR(s->create_pools(options));
  // Operators take their pool at run time; creation needs none.
  pthreadpool_t creation_pool = s->pools_[0];

  ArenaPlanOptions plan_options;
  plan_options.threads = s->threads_;
  plan_options.element_bytes = precision == Precision::kFp16 ? 2 : 4;
  plan_options.count_cross_thread_writes = options.profile;
  const ArenaPlan plan = plan_arena(model.graph(), wanted, plan_options);
  std::vector<float*> tensor_data, io_data;
  EGP_RETURN_IF_ERROR(s->allocate_arena(plan, creation_pool, &tensor_data, &io_data));

  const size_t xnn_bytes_before = xnnpack_memory_stats().live_bytes;
  EGP_RETURN_IF_ERROR(s->prepare_ops(plan, tensor_data, creation_pool));
  s->take_steps(plan);
  EGP_RETURN_IF_ERROR(s->allocate_scratch(creation_pool));
  s->packed_weight_bytes_ = xnnpack_memory_stats().live_bytes - xnn_bytes_before;
  s->op_ms_.assign(s->ops_.size(), 0.0);

  // Prepare ran on the largest pool, whose workers would spin on after it; frames start on one
  // thread, so they would spin on into the first frames too, beside the app.
  for (pthreadpool_t pool : s->pools_) yield_pool_workers(pool);

  s->bind_input_and_outputs(io_data);
  *out = std::move(s);
  return Status();
}

Status Session::create_pools(const SessionOptions& options) {
  threads_ = effective_threads(options.threads);
  const ThreadChoice::Mode mode = options.alternate_threads ? ThreadChoice::Mode::kAlternate
                                  : options.adapt_threads     ? ThreadChoice::Mode::kAdaptive
                                                              : ThreadChoice::Mode::kFixed;
  thread_choice_ = ThreadChoice(threads_, mode);
  for (int c = 0; c < thread_choice_.candidate_count(); ++c) {
    const int n = thread_choice_.threads_of(c);
    if (n == 1) continue;
    pools_[static_cast<size_t>(c)] = pthreadpool_create(static_cast<size_t>(n));
    if (!pools_[static_cast<size_t>(c)]) return internal_error("cannot create a thread pool of " + std::to_string(n));
  }
  return Status();
}

Status Session::allocate_arena(const ArenaPlan& plan, pthreadpool_t pool, std::vector<float*>* tensor_data,
                               std::vector<float*>* io_data) {
  const fb::Model& g = model_->graph();
  arena_bytes_ = plan.arena_bytes;
  cross_thread_write_bytes_ = plan.cross_thread_write_bytes;
  cross_thread_write_bytes_by_size_ = plan.cross_thread_write_bytes_by_size;
  // Faulted in now, at prepare, so the first run does not pay for it.
  arena_ = static_cast<float*>(allocate_pages(plan.arena_bytes, /*populate=*/true));
  if (!arena_ && plan.arena_bytes) return Status(StatusCode::kOutOfMemory, "cannot allocate the arena of " + std::to_string(plan.arena_bytes) + " bytes");
  tensor_data->assign(g.tensors()->size(), nullptr);
  for (size_t t = 0; t < tensor_data->size(); ++t)
    if (plan.tensor_offset[t] >= 0) (*tensor_data)[t] = reinterpret_cast<float*>(reinterpret_cast<char*>(arena_) + plan.tensor_offset[t]);
  *io_data = *tensor_data;  // the fp32 input and output, whatever the precision
  if (precision_ == Precision::kFp16) {
    half_boundary_ = std::make_unique<HalfBoundary>();
    EGP_RETURN_IF_ERROR(half_boundary_->prepare(g, tensor_data, io_data, pool));
  }
  return Status();
}

Status Session::prepare_ops(const ArenaPlan& plan, const std::vector<float*>& tensor_data, pthreadpool_t pool) {
  const fb::Model& g = model_->graph();
  const kernels::KernelTable& kernel_table = kernels::best_kernel_table();
  for (uint32_t i = 0; i < g.ops()->size(); ++i) {
    if (!plan.op_enabled[i]) continue;
    OpContext ctx{model_, g.ops()->Get(i), tensor_data.data(), pool, &kernel_table};
    ctx.half = precision_ == Precision::kFp16;
    ctx.half_kernels = &kernels::best_half_kernel_table();
    std::unique_ptr<PreparedOp> op;
    EGP_RETURN_IF_ERROR(create_prepared_op(ctx, &op));
    ops_.push_back(std::move(op));
    op_type_.push_back(static_cast<int>(ctx.op->params_type()));
  }
  return Status();
}

void Session::take_steps(const ArenaPlan& plan) {
  const fb::Model& g = model_->graph();
  std::vector<uint32_t> prepared_index(g.ops()->size(), 0);
  for (uint32_t i = 0, k = 0; i < g.ops()->size(); ++i)
    if (plan.op_enabled[i]) prepared_index[i] = k++;
  steps_ = plan.schedule.steps;
  double total_cost = 0;
  for (const OpStep& step : steps_) {
    for (uint32_t op : step.ops) total_cost += static_cast<double>(op_cost(*g.ops()->Get(op), g));
    cost_share_after_step_.push_back(total_cost);
  }
  for (double& share : cost_share_after_step_) share = total_cost > 0 ? share / total_cost : 1.0;
  reference_ms_after_step_.assign(steps_.size(), 0.0);
  frame_ms_after_step_.assign(steps_.size(), 0.0);
  for (OpStep& step : steps_) {
    for (uint32_t& op : step.ops) op = prepared_index[op];
    chain_status_.resize(std::max(chain_status_.size(), step.chain_count()));
  }
}

Status Session::allocate_scratch(pthreadpool_t pool) {
  // One scratch block for all ops, except that chains side by side each get their own part.
  std::vector<size_t> scratch_offset(ops_.size(), 0);
  size_t scratch_bytes = 0;
  for (const OpStep& step : steps_) {
    size_t used = 0;
    const size_t chains = std::max<size_t>(1, step.chain_count());
    for (size_t k = 0; k < chains; ++k) {
      const uint32_t begin = step.chain_count() ? step.chain_begin[k] : 0;
      const uint32_t end = step.chain_count() ? step.chain_begin[k + 1] : static_cast<uint32_t>(step.ops.size());
      size_t part = 0;
      for (uint32_t j = begin; j < end; ++j) {
        scratch_offset[step.ops[j]] = used;
        part = std::max(part, ops_[step.ops[j]]->scratch_bytes());
      }
      used += (part + kArenaAlignment - 1) / kArenaAlignment * kArenaAlignment;
    }
    scratch_bytes = std::max(scratch_bytes, used);
  }
  if (!scratch_bytes) return Status();
  scratch_ = allocate_pages(scratch_bytes, /*populate=*/true);
  if (!scratch_) return Status(StatusCode::kOutOfMemory, "cannot allocate the ops' scratch of " + std::to_string(scratch_bytes) + " bytes");
  scratch_bytes_ = scratch_bytes;
  for (size_t i = 0; i < ops_.size(); ++i)
    if (ops_[i]->scratch_bytes())
      EGP_RETURN_IF_ERROR(ops_[i]->bind_scratch(static_cast<char*>(scratch_) + scratch_offset[i], pool));
  return Status();
}

void Session::bind_input_and_outputs(const std::vector<float*>& io_data) {
  const fb::Model& g = model_->graph();
  const int32_t in = g.inputs()->Get(0);
  input_ = make_view(model_->tensor(in), io_data[static_cast<size_t>(in)]);
  for (int32_t t : *g.outputs()) {
    TensorView v = make_view(model_->tensor(t), io_data[static_cast<size_t>(t)]);
    outputs_.push_back(std::move(v));
  }
}

Status Session::run(const float* nhwc_input, size_t elements) {
  if (!nhwc_input) return invalid_argument("input is null");
  if (elements != input_.elements)
    return invalid_argument("input has " + std::to_string(elements) + " elements, the model expects " +
                            std::to_string(input_.elements) + " (NHWC [1," + std::to_string(input_.shape[1]) + "," +
                            std::to_string(input_.shape[2]) + "," + std::to_string(input_.shape[3]) + "])");
  if (nhwc_input != input_.data) std::copy(nhwc_input, nhwc_input + elements, input_.data);
  return run();
}

Status Session::run() {
  // XNNPACK's clamps turn NaN into -inf or +inf (x86 max/min drop a NaN operand), so a
  // non-finite input would come out as finite numbers: it is refused instead.
  if (!all_finite(input_.data, input_.elements)) return non_finite_input(input_);
  ++runs_;
  const int candidate = thread_choice_.next();
  last_run_threads_ = thread_choice_.threads_of(candidate);
  pthreadpool_t pool = pools_[static_cast<size_t>(candidate)];
  const auto frame_start = std::chrono::steady_clock::now();
  const auto elapsed_ms = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count(); };
  const uint64_t regions_before = parallel_regions_started();
  if (half_boundary_) EGP_RETURN_IF_ERROR(half_boundary_->convert_input(pool));
  // A frame on another count than the current one is watched: once clearly losing, the rest runs
  // on the caller's thread and the count is charged the pace it had (ThreadChoice::should_abandon).
  // Frames on the current count leave the time profile the watched ones are measured against.
  const bool choosing = thread_choice_.candidate_count() > 1;
  const bool watched = pool && candidate != thread_choice_.fastest();
  bool abandoned = false;
  double pace_ms = 0;  // of an abandoned frame: what the whole frame would have taken at its pace
  for (size_t k = 0; k < steps_.size(); ++k) {
    const OpStep& step = steps_[k];
    if (step.chain_count()) EGP_RETURN_IF_ERROR(run_chains(step, pool));
    else EGP_RETURN_IF_ERROR(run_op(step.ops[0], step.split ? pool : nullptr));
    if (!choosing) continue;
    frame_ms_after_step_[k] = elapsed_ms();
    if (!watched || abandoned) continue;
    const double share = reference_frame_ms_ > 0 ? reference_ms_after_step_[k] / reference_frame_ms_ : cost_share_after_step_[k];
    if (thread_choice_.should_abandon(candidate, frame_ms_after_step_[k], share)) {
      abandoned = true;
      pace_ms = frame_ms_after_step_[k] / std::max(share, 1e-3);
      // Sent to sleep now: left to spin (a million pauses, tens of ms) they would take CPU from the
      // caller's thread finishing the frame. Most of them are spinning, so this barrier is short.
      yield_pool_workers(pool);
      pool = nullptr;
      ++abandoned_frames_;
    }
  }
  if (choosing && candidate == thread_choice_.fastest() && !steps_.empty()) {
    reference_ms_after_step_.swap(frame_ms_after_step_);
    reference_frame_ms_ = reference_ms_after_step_.back();
  }
  if (half_boundary_) EGP_RETURN_IF_ERROR(half_boundary_->convert_outputs(pool));
  yield_pool_workers(pool);
  parallel_regions_ += parallel_regions_started() - regions_before;
  // The first frame pays for cold caches and page faults: it would make its count look slow.
  if (runs_ > 1 || abandoned) thread_choice_.record(candidate, abandoned ? pace_ms : elapsed_ms());
  return Status();
}

Status Session::run_op(uint32_t op, pthreadpool_t pool) {
  // One path for both modes: reading the clock only when profiling costs a predictable branch.
  const auto start = profile_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point();
  const Status status = ops_[op]->run(pool);
  if (profile_) op_ms_[op] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return status;
}

Status Session::run_chains(const OpStep& step, pthreadpool_t pool) {
  running_step_ = &step;
  run_tasks(pool, step.chain_count(), &Session::run_chain, this);  // its start and end order the accesses
  for (size_t k = 0; k < step.chain_count(); ++k) EGP_RETURN_IF_ERROR(chain_status_[k]);
  return Status();
}

// One chain, whole, on whichever thread took it.
void Session::run_chain(void* session, size_t chain) {
  Session& s = *static_cast<Session*>(session);
  const OpStep& step = *s.running_step_;
  Status status;
  for (uint32_t j = step.chain_begin[chain]; j < step.chain_begin[chain + 1] && status.ok(); ++j) status = s.run_op(step.ops[j], nullptr);
  s.chain_status_[chain] = std::move(status);
}

size_t Session::chained_ops() const {
  size_t n = 0;
  for (const OpStep& step : steps_) n += step.chain_count() ? step.ops.size() : 0;
  return n;
}

size_t Session::chains() const {
  size_t n = 0;
  for (const OpStep& step : steps_) n += step.chain_count();
  return n;
}

int Session::find_output(const std::string& name) const {
  for (size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<OpTiming> Session::profile() const {
  if (!profile_) return {};  // nothing was timed: no all-zero table
  std::map<int, OpTiming> by_type;
  for (size_t i = 0; i < ops_.size(); ++i) {
    OpTiming& t = by_type[op_type_[i]];
    t.type = fb::EnumNameOpParams(static_cast<fb::OpParams>(op_type_[i]));
    t.total_ms += op_ms_[i];
    t.calls += runs_;
  }
  std::vector<OpTiming> r;
  for (auto& [type, t] : by_type) r.push_back(t);
  return r;
}

}  // namespace egp
