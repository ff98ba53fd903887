// Allocations do not grow with the rows of a FAP table: train and classify
// (posteriors written as CSV) allocate per block of rows, never per row.
// Counted by replacing the global operator new and delete of this test
// program (its own executable, so no other test is counted). std::string
// and std::vector allocate through operator new; a row's id here is longer
// than a string's inline buffer, so a copy of a row made per row would
// count at least once per row.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "test_util.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace fapbayes {
namespace {

// Allocations made by one in-process command.
long long Allocations(const std::vector<std::string>& argv) {
  const long long before = g_allocations.load();
  const test::CliResult r = test::RunCli(argv);
  EXPECT_LE(r.status, 0) << r.err;
  return g_allocations.load() - before;
}

TEST(Allocations, TrainAndClassifyAllocatePerBlockNotPerRow) {
  test::TempDir dir;
  // 40,002 and 80,004 rows (6 classes), ids such as synth001_anger_0001: 19 characters.
  for (const auto& [name, per_class] : {std::pair<std::string, std::string>{"small", "6667"}, {"large", "13334"}}) {
    const test::CliResult r = test::RunCli({"synth", "--format", "fapcsv", "--per-class", per_class, "--subjects", "300", "--seed", "2", "--out", dir / name});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const long long train_small = Allocations({"train", dir / "small", "-o", dir / "m1.json"});
  const long long train_large = Allocations({"train", dir / "large", "-o", dir / "m2.json"});
  const long long classify_small = Allocations({"classify", dir / "small", "--model", dir / "m1.json", "-o", dir / "p1.csv"});
  const long long classify_large = Allocations({"classify", dir / "large", "--model", dir / "m1.json", "-o", dir / "p2.csv"});
  // 40,002 rows more: one allocation per row would be 40,002 more; what is
  // per block (of 2,048 lines read, 4,096 rows classified, 64 rows of a
  // cell's scatter) is a few thousand at most.
  EXPECT_LT(train_large - train_small, 4000) << train_small << " then " << train_large;
  EXPECT_LT(classify_large - classify_small, 4000) << classify_small << " then " << classify_large;
  EXPECT_GT(classify_small, 0) << "the counter counts";
  std::printf("allocations: train %lld then %lld, classify %lld then %lld\n", train_small, train_large, classify_small, classify_large);
}

}  // namespace
}  // namespace fapbayes
