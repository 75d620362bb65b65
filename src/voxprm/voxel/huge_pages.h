#pragma once
// An allocator for the voxel layer's big per-voxel buffers. Blocks of 256 KiB and more are mapped
// directly as whole 2 MiB-aligned blocks, advised as transparent huge pages on Linux, so that the
// distance passes that stride through the grid (one row per megabyte) do not miss the TLB on every
// row and the first touch faults once per 2 MiB instead of once per 4 KiB. Page faults are
// expensive on a virtual machine, and the threshold of 256 KiB (not 2 MiB) takes in buffers as
// small as a coarse grid's distance field (docs/benchmarks.md, "Huge pages from 256 KiB").
// Memory comes zero-filled (fresh pages; small blocks are cleared) and elements are
// default-initialized, so resize() of a trivial type yields zeros without a second pass.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace voxprm {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  /// Smallest block mapped as a huge page (it then takes a whole 2 MiB page).
  static constexpr std::size_t kMapped = std::size_t{256} << 10;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T) - kHuge) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kMapped) {
      const std::size_t rounded = roundUp(bytes);
      void* raw = ::mmap(nullptr, rounded + kHuge, PROT_READ | PROT_WRITE,
                         MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (raw == MAP_FAILED) throw std::bad_alloc();
      // Trim to a 2 MiB-aligned block of `rounded` bytes.
      const auto at = reinterpret_cast<std::uintptr_t>(raw);
      const std::uintptr_t aligned = (at + kHuge - 1) / kHuge * kHuge;
      if (aligned > at) ::munmap(raw, aligned - at);
      const std::size_t tail = at + rounded + kHuge - (aligned + rounded);
      if (tail > 0) ::munmap(reinterpret_cast<void*>(aligned + rounded), tail);
#if defined(MADV_HUGEPAGE)
      ::madvise(reinterpret_cast<void*>(aligned), rounded, MADV_HUGEPAGE);  // advice only
#endif
      return reinterpret_cast<T*>(aligned);
    }
#endif
    void* p = ::operator new(bytes);
    std::memset(p, 0, bytes);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
#if defined(__linux__)
    if (n * sizeof(T) >= kMapped) {
      ::munmap(p, roundUp(n * sizeof(T)));
      return;
    }
#endif
    ::operator delete(p);
  }
  /// Default-initializes (the memory is already zero).
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }

 private:
  static std::size_t roundUp(std::size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }
};

}  // namespace voxprm
