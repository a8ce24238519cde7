#include "common/nn/param_layout.h"

#include <cassert>
#include <sstream>

namespace qs::nn {

int64_t ParamLayout::Add(const std::string& name, const Shape& shape) {
  for ([[maybe_unused]] const auto& t : tensors_) assert(t.name != name);
  tensors_.push_back({name, size_, shape});
  size_ += Numel(shape);
  return tensors_.back().offset;
}

uint64_t ParamLayout::Hash() const {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  auto mix = [&h](const std::string& s) {
    for (unsigned char ch : s) {
      h ^= ch;
      h *= 0x100000001b3ull;
    }
  };
  for (const auto& t : tensors_) {
    std::string key = t.name + "[";
    for (size_t i = 0; i < t.shape.size(); ++i) key += (i ? "," : "") + std::to_string(t.shape[i]);
    mix(key + "];");
  }
  return h;
}

const ParamTensor& ParamLayout::Find(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return t;
  throw LayoutError("no parameter tensor named '" + name + "' in the layout");
}

const ParamTensor& ParamLayout::TensorAt(int64_t index) const {
  for (const auto& t : tensors_)
    if (index >= t.offset && index < t.offset + t.size()) return t;
  throw LayoutError("parameter index " + std::to_string(index) + " is outside the layout of " +
                    std::to_string(size_) + " elements");
}

std::string ParamLayout::ToString() const {
  std::ostringstream os;
  for (const auto& t : tensors_) os << t.name << ' ' << ShapeString(t.shape) << " @" << t.offset << '\n';
  return os.str();
}

}  // namespace qs::nn
