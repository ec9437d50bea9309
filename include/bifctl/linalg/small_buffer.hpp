// Work space of `size` doubles for a kernel: on the stack when it fits in
// kStack (the usual case: a few state vectors or one matrix row), on the heap
// otherwise, so that the hot loops allocate nothing for ordinary models.
// The contents start zeroed.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace bifctl {

template <std::size_t kStack>
class SmallBuffer {
 public:
  explicit SmallBuffer(std::size_t size) {
    if (size > kStack) {
      heap_.assign(size, 0.0);
      data_ = heap_.data();
    } else {
      std::fill(stack_, stack_ + size, 0.0);
    }
  }
  SmallBuffer(const SmallBuffer&) = delete;
  SmallBuffer& operator=(const SmallBuffer&) = delete;
  double* data() { return data_; }

 private:
  alignas(32) double stack_[kStack];
  std::vector<double> heap_;
  double* data_ = stack_;
};

}  // namespace bifctl
