// A named layout of one contiguous parameter buffer: (name, offset, shape) per tensor.
//
// PolicyNet keeps all its parameters in one float buffer; gradients and the Adam moments are
// buffers of the same size interpreted through the same layout, so an optimiser step is a loop
// over one array and a weights message is one array plus the layout's hash. Tensors are packed
// back to back in the order they were added, without padding.
//
// The hash identifies the layout (names, shapes and order), not the values: two networks with the
// same hash can exchange parameters. It is FNV-1a 64 over "name[d0,d1,...];" for every tensor, so
// it is the same on every machine.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/nn/tensor.h"

namespace qs::nn {

// Parameters that do not fit a layout: wrong hash, wrong names or shapes, wrong size.
class LayoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParamTensor {
  std::string name;
  int64_t offset = 0;  // in elements, from the start of the buffer
  Shape shape;
  int64_t size() const { return Numel(shape); }
};

class ParamLayout {
 public:
  // Appends a tensor and returns its offset. Names must be unique (asserted).
  int64_t Add(const std::string& name, const Shape& shape);

  const std::vector<ParamTensor>& tensors() const { return tensors_; }
  // Total number of elements.
  int64_t size() const { return size_; }
  uint64_t Hash() const;
  // The tensor with this name; LayoutError if there is none.
  const ParamTensor& Find(const std::string& name) const;
  // The tensor that holds element `index` of the buffer (for error messages and gradient checks).
  const ParamTensor& TensorAt(int64_t index) const;
  // One line per tensor: "name [shape] @offset".
  std::string ToString() const;

 private:
  std::vector<ParamTensor> tensors_;
  int64_t size_ = 0;
};

}  // namespace qs::nn
