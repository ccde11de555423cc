// Large arrays on transparent huge pages: BigVector (std::vector for the per-entry arrays:
// neighbour rows, pair data, search buffers) and advise_huge_pages for Eigen's arrays.
#pragma once

#include <sys/mman.h>

#include <cspm/types.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace cspm {

/// Arrays of at least this size go on huge pages: mapping the arrays of 10^6 particles 4 KiB at
/// a time is a sizeable part of a short run where page faults are dear (virtual machines), and
/// 2 MiB pages take 512x fewer faults. MADV_HUGEPAGE is advice: where transparent huge pages are
/// off, the pages stay 4 KiB. From 1 MiB: a BigVector of 1-4 MiB then maps (and zeroes) up to
/// 1 MiB more, in exchange for fewer faults in mid-sized runs.
inline constexpr std::size_t kHugeBytes = std::size_t(1) << 20;
inline constexpr std::size_t kHugePage = std::size_t(2) << 20;  // x86-64's huge page

/// Asks for huge pages for the whole 2 MiB pages of [p, p + bytes), memory not yet written
/// (pages already mapped keep their size); nothing below kHugeBytes. The start goes down to a
/// page boundary less than 4 KiB before p: malloc's large blocks are mappings (2 MiB-aligned by
/// the kernel) whose first bytes are malloc's header, so that page holds only this block.
inline void advise_huge_pages(const void* p, std::size_t bytes) {
  if (bytes < kHugeBytes) return;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p), into = a & (kHugePage - 1);
  const std::uintptr_t first = into < 4096 ? a - into : a - into + kHugePage;
  const std::uintptr_t last = (a + bytes) & ~std::uintptr_t(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

/// a.resize(rows, cols) of an Eigen array, asking for huge pages when that allocates: the values
/// are undefined (for a caller that writes each before reading it).
template <class A>
void resize_big(A& a, Index rows, Index cols) {
  if (a.rows() == rows && a.cols() == cols) return;
  a.resize(rows, cols);
  advise_huge_pages(a.data(), sizeof(typename A::Scalar) * std::size_t(a.size()));
}
/// a.conservativeResize(rows, cols): the values of the common part kept, huge pages asked for
/// when the block moved. Through realloc, in place where the block can grow or shrink: for a
/// vector only with the one-argument form (the two-argument one copies into a new block).
template <class A>
void conservative_resize_big(A& a, Index rows, Index cols) {
  if (a.rows() == rows && a.cols() == cols) return;
  const void* before = a.data();
  if constexpr (A::IsVectorAtCompileTime)
    a.conservativeResize(rows * cols);
  else
    a.conservativeResize(rows, cols);
  if (a.data() != before)
    advise_huge_pages(a.data(), sizeof(typename A::Scalar) * std::size_t(a.size()));
}
/// resize_big, then every value 0 (Eigen's setZero(rows, cols)).
template <class A>
void zero_big(A& a, Index rows, Index cols) {
  resize_big(a, rows, cols);
  a.setZero();
}

/// v.resize(n), with a quarter more capacity when it must grow: neighbour rows grow a little from
/// search to search, and with just the room they needed, each search moved them to new memory
/// (for a BigVector: mapped anew, on one thread while the others wait). keep = false: the old
/// entries are dropped first, not copied (for a caller that writes every entry next).
template <class V>
void resize_with_room(V& v, std::size_t n, bool keep = true) {
  if (n > v.capacity()) {
    if (!keep) v.clear();
    v.reserve(n + n / 4);
  }
  v.resize(n);
}

/// Blocks of kHugeBytes or more are mapped directly, with huge pages; smaller ones come from
/// std::allocator. resize(n) leaves new elements default-initialised (not zeroed).
template <class T>
struct BigAllocator {
  using value_type = T;

  BigAllocator() = default;
  template <class U>
  BigAllocator(const BigAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
#ifndef __SANITIZE_ADDRESS__  // AddressSanitizer checks only what operator new hands out
    if (const std::size_t bytes = mapped(n)) {
      void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      advise_huge_pages(p, bytes);
      return static_cast<T*>(p);
    }
#endif
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
#ifndef __SANITIZE_ADDRESS__
    if (const std::size_t bytes = mapped(n)) {
      munmap(p, bytes);
      return;
    }
#endif
    std::allocator<T>{}.deallocate(p, n);
  }
  /// Default-initialisation: resize(n) does not zero the new elements.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const BigAllocator<U>&) const noexcept {
    return true;
  }

 private:
  /// Bytes mapped for n elements: whole 2 MiB pages (the kernel then aligns the mapping to
  /// them), or 0 below kHugeBytes (std::allocator's block).
  static std::size_t mapped(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    return bytes < kHugeBytes ? 0 : (bytes + kHugePage - 1) & ~(kHugePage - 1);
  }
};

template <class T>
using BigVector = std::vector<T, BigAllocator<T>>;

}  // namespace cspm
