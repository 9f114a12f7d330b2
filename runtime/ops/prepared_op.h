// The per-op interface between Session and the op implementations in runtime/ops/.
//
// create_*_op runs at prepare: it resolves every tensor to its arena address, creates and sets
// up XNNPACK operators (packing weights), and fixes all parameters. PreparedOp::run then only
// computes: no allocation, no logging, no checks of anything load or prepare already checked.
#pragma once

#include <pthreadpool.h>
#include <xnnpack.h>

#include <cstdint>

#include <memory>
#include <string>

#include "base/status.h"
#include "kernels/kernel_table.h"
#include "runtime/model.h"

namespace egp {

class PreparedOp {
 public:
  virtual ~PreparedOp() = default;
  virtual Status run(pthreadpool_t threadpool) = 0;
  // Working memory the op needs only while it runs: the session gives such ops one shared block
  // (chains that run side by side their own parts of it) through bind_scratch() after all ops
  // are created.
  virtual size_t scratch_bytes() const { return 0; }
  virtual Status bind_scratch(void* /*scratch*/, pthreadpool_t /*threadpool*/) { return Status(); }
};

struct OpContext {
  const Model* model;
  const fb::Op* op;
  float* const* tensor_data;  // arena address of every tensor (nullptr when not stored)
  pthreadpool_t threadpool;   // the session's pool (nullptr = caller's thread)
  const kernels::KernelTable* kernels;
  // An fp16 session (Precision::kFp16): every tensor_data address holds IEEE halves, and the op
  // computes in fp16 with these kernels and XNNPACK's f16 operators.
  bool half = false;
  const kernels::HalfKernelTable* half_kernels = nullptr;

  const fb::Tensor& tensor(int32_t index) const { return model->tensor(index); }
  float* input(uint32_t i) const { return tensor_data[op->inputs()->Get(i)]; }
  float* output(uint32_t i = 0) const { return tensor_data[op->outputs()->Get(i)]; }
  uint16_t* input_half(uint32_t i) const { return reinterpret_cast<uint16_t*>(input(i)); }
  uint16_t* output_half(uint32_t i = 0) const { return reinterpret_cast<uint16_t*>(output(i)); }
  const fb::Tensor& input_tensor(uint32_t i) const { return tensor(op->inputs()->Get(i)); }
  const fb::Tensor& output_tensor(uint32_t i = 0) const { return tensor(op->outputs()->Get(i)); }
  // "op 12 'Conv_34'", for error messages.
  std::string describe() const;
};

size_t tensor_elements(const fb::Tensor& t);
int tensor_dim(const fb::Tensor& t, int i);

// Within a frame the pool's workers spin between ops: a region that has to wake a sleeping worker
// first costs a futex wake-up and a scheduler turn, and a frame has ~200 regions (yielding after
// every op made 2 threads only 1.3x faster than 1 on two idle cores). The frame's end sends them
// to sleep (yield_pool_workers): pthreadpool would otherwise spin a million pause instructions
// (tens of ms) after the last op, starving an app's render thread on the same cores.
inline constexpr uint32_t kPoolFlags = 0;

// One empty region with PTHREADPOOL_FLAG_YIELD_WORKERS: the workers sleep until the next frame.
void yield_pool_workers(pthreadpool_t pool);

// Runs fn(context, begin, count) over [0, range) in tiles on the pool.
void parallel_for(pthreadpool_t pool, size_t range, size_t tile, pthreadpool_task_1d_tile_1d_t fn, void* context);
// Runs fn(context, i) for i in [0, count), each on one thread of the pool (pthreadpool's shares
// and stealing), or all on the caller without a pool.
void run_tasks(pthreadpool_t pool, size_t count, pthreadpool_task_1d_t fn, void* context);
// Runs a set-up XNNPACK operator on the pool (one parallel region at this XNNPACK commit).
Status run_xnn_operator(xnn_operator_t op, pthreadpool_t pool);
// Parallel regions (pool calls, each ending at a barrier) started on the calling thread so far:
// Session reads it around a frame for the profile's regions per frame.
uint64_t parallel_regions_started();

}  // namespace egp
