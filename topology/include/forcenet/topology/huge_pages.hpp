// Big arrays on 2 MB pages. A page fault costs about 12 us on the virtual
// machines this project is measured on (docs/performance.md, "Readers and
// writers"), so a fresh process that writes a 5 MB array once spends more
// on its 1280 first touches than on the writing. Transparent huge pages are
// usually enabled "madvise" only: an allocation asks for them by placing the
// block on 2 MB boundaries and calling madvise(MADV_HUGEPAGE), after which
// one fault maps and zeroes 2 MB (about 0.1-0.2 ms).
//
// The price is memory: a block of at least kHugeBlock bytes is rounded up to
// whole 2 MB pages, and a page that is touched at all is resident whole, so
// each live block may hold up to 2 MB more than it uses. Smaller blocks go
// to operator new as before.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace forcenet::topology::detail {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
// From here on one 2 MB fault is cheaper than the 4 kB faults it replaces
// (64 of them at 256 kB, ~0.8 ms against ~0.2 ms).
inline constexpr std::size_t kHugeBlock = std::size_t{256} << 10;

// A block of `bytes` (>= kHugeBlock) on 2 MB pages, freed with std::free;
// nullptr when there is no memory for it.
inline void* try_allocate_on_huge_pages(std::size_t bytes) noexcept {
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  if (rounded < bytes) return nullptr;
  void* p = std::aligned_alloc(kHugePage, rounded);
#ifdef MADV_HUGEPAGE
  // Only a hint: without THP (or with it off) the block is ordinary memory.
  if (p) ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

inline void* allocate_on_huge_pages(std::size_t bytes) {
  void* p = try_allocate_on_huge_pages(bytes);
  if (!p) throw std::bad_alloc();
  return p;
}

// The allocator of the network's arrays: blocks of kHugeBlock bytes or more
// on huge pages, smaller ones from operator new. Stateless, so vectors that
// use it move and swap like ordinary ones.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kHugeBlock) return static_cast<T*>(allocate_on_huge_pages(bytes));
    return static_cast<T*>(::operator new(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) >= kHugeBlock) std::free(p);
    else ::operator delete(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

}  // namespace forcenet::topology::detail
