// Forked worker processes: outputs in worker order, progress over every unit, a failing worker is
// an error naming the job; the parallel map keeps index order whatever the worker count.
#include "uap_core/parallel.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace uap::core {
namespace {

TEST(RunWorkers, OutputsInWorkerOrderAndProgressOverEveryUnit) {
  int last = -1;
  int calls = 0;
  const auto out = run_workers(
      3,
      [](int j, const std::function<void()>& tick) {
        for (int k = 0; k <= j; ++k) tick();  // worker j finishes j + 1 units
        return "worker " + std::to_string(j);
      },
      [&](int done) {
        last = done;
        ++calls;
      },
      "test");
  EXPECT_EQ(out, (std::vector<std::string>{"worker 0", "worker 1", "worker 2"}));
  EXPECT_EQ(last, 6);  // 1 + 2 + 3 units
  EXPECT_GE(calls, 2);  // 0 first, then at least the end
}

TEST(RunWorkers, AFailingWorkerIsAnErrorNamingTheJob) {
  try {
    (void)run_workers(
        2,
        [](int j, const std::function<void()>&) -> std::string {
          if (j == 1) throw std::runtime_error("boom");
          return "ok";
        },
        [](int) {}, "the job");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the job"), std::string::npos) << e.what();
  }
}

TEST(ParallelMap, IndexOrderWithAnyWorkerCount) {
  const auto square = [](int i) { return std::to_string(i * i); };
  const auto one = parallel_map(7, 1, square, [](int) {});
  const auto three = parallel_map(7, 3, square, [](int) {});
  EXPECT_EQ(one, three);
  ASSERT_EQ(three.size(), 7u);
  EXPECT_EQ(three[6], "36");
}

}  // namespace
}  // namespace uap::core
