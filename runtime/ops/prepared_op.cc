#include "runtime/ops/prepared_op.h"

namespace egp {
namespace {
thread_local uint64_t regions_started = 0;
}  // namespace

std::string OpContext::describe() const {
  return "op '" + (op->name() ? op->name()->str() : std::string()) + "' (" + fb::EnumNameOpParams(op->params_type()) + ")";
}

size_t tensor_elements(const fb::Tensor& t) {
  size_t n = 1;
  for (int32_t d : *t.shape()) n *= static_cast<size_t>(d);
  return n;
}

int tensor_dim(const fb::Tensor& t, int i) { return t.shape()->Get(static_cast<uint32_t>(i)); }

void parallel_for(pthreadpool_t pool, size_t range, size_t tile, pthreadpool_task_1d_tile_1d_t fn, void* context) {
  if (range == 0) return;
  if (pool && range > tile) ++regions_started;  // pthreadpool runs a single tile on the caller
  pthreadpool_parallelize_1d_tile_1d(pool, fn, context, range, tile, kPoolFlags);
}

void run_tasks(pthreadpool_t pool, size_t count, pthreadpool_task_1d_t fn, void* context) {
  if (pool && count > 1 && pthreadpool_get_threads_count(pool) > 1) ++regions_started;
  pthreadpool_parallelize_1d(pool, fn, context, count, kPoolFlags);
}

Status run_xnn_operator(xnn_operator_t op, pthreadpool_t pool) {
  if (pool) ++regions_started;
  if (xnn_run_operator(op, pool) != xnn_status_success) return internal_error("xnn_run_operator failed");
  return Status();
}

void yield_pool_workers(pthreadpool_t pool) {
  if (!pool || pthreadpool_get_threads_count(pool) < 2) return;
  ++regions_started;
  pthreadpool_parallelize_1d(pool, [](void*, size_t) {}, nullptr, pthreadpool_get_threads_count(pool),
                             PTHREADPOOL_FLAG_YIELD_WORKERS);
}

uint64_t parallel_regions_started() { return regions_started; }

}  // namespace egp
