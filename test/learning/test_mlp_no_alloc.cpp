// MlpEvaluator::evaluate allocates nothing after construction (STYLE.md: the hot path allocates
// nothing). This binary counts every allocation: global operator new/delete are replaced, and so
// are malloc and its relatives (Eigen's aligned allocator and some library paths call malloc
// directly), forwarding to glibc's own __libc_* functions.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "mlp_test_models.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) { count(); return __libc_malloc(n); }
void* calloc(std::size_t n, std::size_t s) { count(); return __libc_calloc(n, s); }
void* realloc(void* p, std::size_t n) { count(); return __libc_realloc(p, n); }
void* memalign(std::size_t a, std::size_t n) { count(); return __libc_memalign(a, n); }
void* aligned_alloc(std::size_t a, std::size_t n) { count(); return __libc_memalign(a, n); }
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  count();
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace edwa {
namespace {

TEST(MlpNoAlloc, TheCounterSeesAllocations) {
  counting = true;
  allocations = 0;
  Eigen::MatrixXf* m = new Eigen::MatrixXf(100, 100);  // operator new + Eigen's aligned malloc
  delete m;
  void* p = std::malloc(64);
  std::free(p);
  counting = false;
  EXPECT_GE(allocations.load(), 3);
}

TEST(MlpNoAlloc, EvaluationAllocatesNothingAfterWarmUp) {
  const MlpModel m = MlpModel::parse(test::modelJson({}), "alloc.json");
  const Eigen::Index max_batch = 10000;
  MlpEvaluator eval(m, max_batch);
  eval.inputs() = test::randomInputs(m, max_batch, 3);
  eval.inputs()(1, 17) = std::numeric_limits<float>::quiet_NaN();  // the invalid path too
  Eigen::MatrixXf x = test::randomInputs(m, 300, 4), y(2, 300);
  ValidityFlags ok(300);
  eval.evaluate(max_batch);  // warm-up
  eval.evaluate(x, y, ok);

  counting = true;
  allocations = 0;
  int invalid = 0;
  for (const Eigen::Index n : {Eigen::Index(1), Eigen::Index(100), Eigen::Index(777), max_batch})
    invalid += eval.evaluate(n);
  invalid += eval.evaluate(x, y, ok);                                     // caller's buffers
  invalid += eval.evaluate(x.leftCols(150), y.leftCols(150), ok.head(150));  // blocks of them
  counting = false;
  EXPECT_EQ(allocations.load(), 0) << "evaluate() allocated";
  EXPECT_EQ(invalid, 3);  // the NaN sample (column 17) in the batches of 100, 777 and 10000
}

}  // namespace
}  // namespace edwa
