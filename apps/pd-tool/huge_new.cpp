// pd-tool's global operator new: blocks of 256 kB or more on 2 MB pages
// (forcenet/topology/huge_pages.hpp), everything else from malloc.
//
// Why: pd-tool is a short-lived process that writes each of its big arrays
// (the network, the filtration's records and edges, the backend's
// coboundaries) once, into fresh memory. With 4 kB pages at ~12 us a fault,
// those first touches cost a fresh 75k-particle run more than the reading,
// the filtration and the persistence did in warm memory (docs/performance.md,
// "Readers and writers", "A fresh process"). The library's own network
// arrays ask for huge pages themselves; this covers the arrays of the
// filtration and the backends, which are ordinary std::vectors.
//
// Every block is freed with std::free (aligned_alloc's blocks too), so the
// unsized operator delete needs no record of which kind a block is. Under
// the sanitizers, which bring their own operator new, nothing is replaced.
#include <cstdlib>
#include <new>

#include "forcenet/topology/huge_pages.hpp"

// GCC says so with __SANITIZE_*__, Clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FORCENET_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define FORCENET_SANITIZED 1
#endif
#endif

#ifndef FORCENET_SANITIZED

namespace {

void* allocate(std::size_t bytes) {
  for (;;) {
    void* p = bytes >= forcenet::topology::detail::kHugeBlock
                  ? forcenet::topology::detail::try_allocate_on_huge_pages(bytes)
                  : std::malloc(bytes == 0 ? 1 : bytes);
    if (p) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocate(std::size_t bytes, const std::nothrow_t&) noexcept {
  try {
    return allocate(bytes);
  } catch (...) {
    return nullptr;
  }
}

}  // namespace

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t& tag) noexcept { return allocate(bytes, tag); }
void* operator new[](std::size_t bytes, const std::nothrow_t& tag) noexcept { return allocate(bytes, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

#endif
