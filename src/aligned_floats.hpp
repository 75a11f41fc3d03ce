// `arrays` float arrays of `count` entries in one zero-filled allocation
// (or one the caller fills),
// each 64-byte aligned and padded to a multiple of 16 floats; and
// AlignedArray<T>, a fixed-size uninitialised array for data written once.
//
// Large allocations (>= 4 MiB) are 2 MiB aligned and offered to the kernel's
// transparent huge pages: on a VM a first-touch page fault costs
// microseconds, and 4 KiB pages made prepare() and NormalIndex::build()
// spend most of their time faulting in their own fresh output.
#pragma once

#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <utility>

namespace glint::detail {

inline void* allocate_aligned(std::size_t bytes) {
  constexpr std::size_t huge = std::size_t{2} << 20;
  if (bytes >= 2 * huge) {
    const std::size_t rounded = (bytes + huge - 1) / huge * huge;
    void* p = std::aligned_alloc(huge, rounded);
    if (!p) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure is harmless
    return p;
  }
  void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!p) throw std::bad_alloc();
  return p;
}

struct FreeAligned {
  void operator()(void* p) const noexcept { std::free(p); }
};

class AlignedFloats {
 public:
  AlignedFloats() = default;
  AlignedFloats(std::size_t arrays, std::size_t count) : AlignedFloats(arrays, count, Unfilled{}) {
    if (bytes()) std::memset(data_.get(), 0, bytes());
  }
  // Not zero-filled, for a caller that writes every entry, the padding to
  // stride() included (on threads of its own: the first touch of fresh
  // memory is most of a fill's cost).
  struct Unfilled {};
  AlignedFloats(std::size_t arrays, std::size_t count, Unfilled) : arrays_(arrays) {
    constexpr std::size_t max = std::numeric_limits<std::size_t>::max();
    if (count > max - 15) throw std::length_error("glint: too many triangles");
    stride_ = (count + 15) / 16 * 16;
    if (arrays != 0 && stride_ > max / sizeof(float) / arrays) throw std::length_error("glint: too many triangles");
    const std::size_t bytes = stride_ * arrays * sizeof(float);
    if (bytes == 0) return;
    data_.reset(static_cast<float*>(allocate_aligned(bytes)));
  }
  AlignedFloats clone() const {
    AlignedFloats c(arrays_, stride_);
    if (bytes()) std::memcpy(c.data_.get(), data_.get(), bytes());
    return c;
  }
  float* operator[](std::size_t array) const noexcept { return data_.get() + array * stride_; }
  std::size_t bytes() const noexcept { return stride_ * arrays_ * sizeof(float); }
  std::size_t arrays() const noexcept { return arrays_; }
  std::size_t stride() const noexcept { return stride_; }  // entries per array

 private:
  std::unique_ptr<float, FreeAligned> data_;
  std::size_t arrays_ = 0;
  std::size_t stride_ = 0;
};

// `count` T's, not initialised: for arrays the caller fills completely.
template <class T>
class AlignedArray {
 public:
  AlignedArray() = default;
  explicit AlignedArray(std::size_t count) : count_(count) {
    if (count > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::length_error("glint: too many triangles");
    if (count) data_.reset(static_cast<T*>(allocate_aligned(count * sizeof(T))));
  }
  // A moved-from array is empty (size() 0), not a count over a null pointer.
  AlignedArray(AlignedArray&& o) noexcept : data_(std::move(o.data_)), count_(std::exchange(o.count_, 0)) {}
  AlignedArray& operator=(AlignedArray&& o) noexcept {
    data_ = std::move(o.data_);
    count_ = std::exchange(o.count_, 0);
    return *this;
  }
  T* data() const noexcept { return data_.get(); }
  T& operator[](std::size_t i) const noexcept { return data_.get()[i]; }
  std::size_t size() const noexcept { return count_; }
  bool empty() const noexcept { return count_ == 0; }

 private:
  std::unique_ptr<T, FreeAligned> data_;
  std::size_t count_ = 0;
};

}  // namespace glint::detail
