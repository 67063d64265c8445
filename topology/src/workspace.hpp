// Scratch arrays that outlive the call that used them, in one pool per
// element type shared by all threads.
//
// Why: the filtration and the native backend need a dozen arrays of a few MB
// for a large network, and used to allocate and free them on every call.
// glibc hands big freed blocks back to the kernel (munmap, or trimming the
// heap of a thread's arena), so the next call page-faults on fresh zeroed
// memory, and the page faults of two threads serialise in the kernel: two
// Python threads running persistence got 0.8-1.0x instead of 2x
// (docs/python.md, "Threads"). A Pooled<T> takes the roomiest vector of its
// type from the pool and gives it back, emptied but with its capacity, when it
// goes out of scope, so the next call writes into pages the process already
// has. The pool is shared rather than per thread because Python's
// threading.Thread (and pd-tool's workers) are often new threads, which would
// start with an empty pool of their own.
//
// What it costs: the process keeps about the scratch memory of its largest
// concurrent calls (at most kKeep arrays of each element type) until it exits;
// a mutex is taken twice per array, a few dozen times per call.
#pragma once

#include <cstddef>
#include <mutex>
#include <utility>
#include <vector>

namespace forcenet::topology::detail {

template <class T>
class Pooled {
public:
  Pooled() : v_(take()) {}
  ~Pooled() { give(std::move(v_)); }
  Pooled(const Pooled&) = delete;
  Pooled& operator=(const Pooled&) = delete;

  std::vector<T>& operator*() noexcept { return v_; }
  const std::vector<T>& operator*() const noexcept { return v_; }
  std::vector<T>* operator->() noexcept { return &v_; }
  const std::vector<T>* operator->() const noexcept { return &v_; }

private:
  static constexpr std::size_t kKeep = 16;

  struct Pool {
    std::mutex mutex;
    std::vector<std::vector<T>> free;
  };
  static Pool& pool() {
    static Pool p;
    return p;
  }
  // The roomiest first: the first array a call asks for is usually its largest.
  static std::vector<T> take() noexcept {
    auto& p = pool();
    std::vector<T> v;
    {
      std::lock_guard lock(p.mutex);
      if (p.free.empty()) return v;
      std::size_t best = 0;
      for (std::size_t k = 1; k < p.free.size(); ++k)
        if (p.free[k].capacity() > p.free[best].capacity()) best = k;
      v = std::move(p.free[best]);
      p.free[best] = std::move(p.free.back());
      p.free.pop_back();
    }
    v.clear();
    return v;
  }
  static void give(std::vector<T>&& v) noexcept {
    if (v.capacity() == 0) return;
    auto& p = pool();
    std::vector<T> dropped;  // freed after the lock is released
    std::lock_guard lock(p.mutex);
    if (p.free.size() >= kKeep) {
      // Full: keep the roomier of this one and the smallest kept.
      std::size_t small = 0;
      for (std::size_t k = 1; k < p.free.size(); ++k)
        if (p.free[k].capacity() < p.free[small].capacity()) small = k;
      if (p.free[small].capacity() < v.capacity()) {
        dropped = std::move(p.free[small]);
        p.free[small] = std::move(v);
      }
      return;
    }
    try {
      p.free.push_back(std::move(v));
    } catch (...) {
      // No room to keep it: it is simply freed.
    }
  }

  std::vector<T> v_;
};

}  // namespace forcenet::topology::detail
