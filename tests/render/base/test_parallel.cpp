// parallelFor (render/base/parallel.h): every index once, in the documented chunks, whichever threads run them;
// loops nested in a chunk and loops started from several threads at once; the first error rethrown.
#include <catch2/catch.hpp>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "render/base/parallel.h"

using namespace fluorosim;

TEST_CASE("parallelFor covers every index once in contiguous chunks of ceil(n / threads)", "[parallel]") {
  for (int threads : {1, 2, 3, 7}) {
    for (size_t n : {size_t(0), size_t(1), size_t(5), size_t(1000)}) {
      std::vector<int> hits(n, 0);
      std::vector<std::pair<size_t, size_t>> chunks;
      std::mutex m;
      parallelFor(threads, n, [&](size_t b, size_t e) {
        for (size_t i = b; i < e; ++i) ++hits[i];
        std::lock_guard<std::mutex> lock(m);
        chunks.emplace_back(b, e);
      });
      for (size_t i = 0; i < n; ++i) REQUIRE(hits[i] == 1);
      size_t chunk = n ? (n + threads - 1) / threads : 0;
      for (auto [b, e] : chunks)
        if (n > 1 && threads > 1) CHECK((b % chunk == 0 && (e - b == chunk || e == n)));
    }
  }
}

TEST_CASE("parallelFor: nested loops and loops from several threads at once finish with every index", "[parallel]") {
  std::atomic<long> total{0};
  parallelFor(4, 8, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i)
      parallelFor(3, 100, [&](size_t b2, size_t e2) { total += static_cast<long>(e2 - b2); });
  });
  CHECK(total == 800);
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&] {
      for (int rep = 0; rep < 200; ++rep)
        parallelFor(2, 64, [&](size_t b, size_t e) {
          for (size_t i = b; i < e; ++i) sum += static_cast<long>(i);
        });
    });
  for (auto& t : callers) t.join();
  CHECK(sum == 4L * 200 * (63 * 64 / 2));
}

TEST_CASE("parallelFor rethrows a chunk's error after every chunk has run, and stays usable", "[parallel]") {
  std::atomic<int> ran{0};
  REQUIRE_THROWS_WITH(parallelFor(4, 4,
                                  [&](size_t b, size_t) {
                                    ++ran;
                                    if (b == 2) throw std::runtime_error("chunk two");
                                  }),
                      "chunk two");
  CHECK(ran == 4);
  std::atomic<int> after{0};
  parallelFor(4, 4, [&](size_t b, size_t e) { after += static_cast<int>(e - b); });
  CHECK(after == 4);
}
