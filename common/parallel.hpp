#pragma once
// Loops split over threads: for work whose pieces are independent and whose result is put together in a fixed
// order afterwards, so that any number of threads gives the same result.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace porepack::common {

/// Calls f(begin, end, t) for `threads` contiguous chunks t = 0, 1, ... of [0, n), chunk 0 on the calling thread and
/// each other on a thread of its own; returns when all have, rethrowing the first chunk's error. Fewer chunks than
/// threads when n is small (at least `grain` items each).
template <class F>
void for_each_chunk(std::size_t n, int threads, F&& f, std::size_t grain = 1024) {
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), n / std::max<std::size_t>(grain, 1)));
  if (chunks == 1) return f(std::size_t{0}, n, 0);
  std::vector<std::exception_ptr> errors(chunks);
  std::vector<std::thread> others;
  auto run = [&](std::size_t t) {
    try {
      f(n * t / chunks, n * (t + 1) / chunks, static_cast<int>(t));
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  for (std::size_t t = 1; t < chunks; ++t) others.emplace_back(run, t);
  run(0);
  for (auto& t : others) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace porepack::common
