// A deliberate data race in a TBB parallel_for body and one between two
// std::threads: scripts/tsan.sh checks that ThreadSanitizer, with the bridge
// and the suppressions it uses for forcenet, still reports both.
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

long shared_total = 0;  // unprotected on purpose

void tbb_race() {
  // Each chunk waits (up to 10 s) until a second thread holds one too: on a
  // busy machine TBB's workers may otherwise wake only after the calling
  // thread has run the whole range alone, and there is no race to report.
  std::atomic<int> entered{0};
  tbb::task_arena arena(4);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, 4, 1), [&](const tbb::blocked_range<int>& r) {
      entered.fetch_add(1);
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (entered.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      for (int i = r.begin(); i != r.end(); ++i)
        for (int k = 0; k < 50000; ++k) shared_total += i + k;
    });
  });
}

void thread_race() {
  std::thread a([] { for (int i = 0; i < 100000; ++i) ++shared_total; });
  std::thread b([] { for (int i = 0; i < 100000; ++i) ++shared_total; });
  a.join();
  b.join();
}

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "tbb") == 0) tbb_race();
  else if (argc == 2 && std::strcmp(argv[1], "threads") == 0) thread_race();
  else return 2;
  std::printf("%ld\n", shared_total);
  return 0;
}
