// The small binary format of the PyTorch golden files (tests/reference), read and written here
// and by tests/reference/torch_reference.py:
//   "QSTENSOR1\n", uint32 count, then per tensor:
//   uint32 name length, name bytes, uint8 dtype (0 float32, 1 uint8, 2 int32, 3 float64, 4 int64),
//   uint32 rank, int64 dims[rank], the values (little-endian, row-major).
// Values are kept as raw bytes and converted on access.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace qs::testing {

struct FileTensor {
  uint8_t dtype = 0;
  std::vector<int64_t> shape;
  std::vector<char> bytes;
  int64_t numel() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return n;
  }
  template <typename T>
  std::vector<T> As() const {
    std::vector<T> out(static_cast<size_t>(numel()));
    for (int64_t i = 0; i < numel(); ++i) {
      switch (dtype) {
        case 0: { float v; std::memcpy(&v, bytes.data() + 4 * i, 4); out[i] = static_cast<T>(v); break; }
        case 1: out[i] = static_cast<T>(static_cast<uint8_t>(bytes[i])); break;
        case 2: { int32_t v; std::memcpy(&v, bytes.data() + 4 * i, 4); out[i] = static_cast<T>(v); break; }
        case 3: { double v; std::memcpy(&v, bytes.data() + 8 * i, 8); out[i] = static_cast<T>(v); break; }
        case 4: { int64_t v; std::memcpy(&v, bytes.data() + 8 * i, 8); out[i] = static_cast<T>(v); break; }
        default: throw std::runtime_error("unknown dtype " + std::to_string(dtype));
      }
    }
    return out;
  }
};

using TensorFile = std::map<std::string, FileTensor>;

inline TensorFile ReadTensorFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  char magic[10];
  in.read(magic, 10);
  if (!in || std::memcmp(magic, "QSTENSOR1\n", 10) != 0) throw std::runtime_error(path + ": not a QSTENSOR1 file");
  auto read = [&](void* p, size_t n) {
    in.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (!in) throw std::runtime_error(path + ": truncated");
  };
  uint32_t count;
  read(&count, 4);
  TensorFile file;
  static const int kSize[] = {4, 1, 4, 8, 8};
  for (uint32_t k = 0; k < count; ++k) {
    uint32_t len;
    read(&len, 4);
    std::string name(len, '\0');
    read(name.data(), len);
    FileTensor t;
    read(&t.dtype, 1);
    if (t.dtype > 4) throw std::runtime_error(path + ": bad dtype for " + name);
    uint32_t rank;
    read(&rank, 4);
    t.shape.resize(rank);
    if (rank) read(t.shape.data(), 8 * rank);
    t.bytes.resize(static_cast<size_t>(t.numel() * kSize[t.dtype]));
    if (!t.bytes.empty()) read(t.bytes.data(), t.bytes.size());
    file[name] = std::move(t);
  }
  return file;
}

class TensorFileWriter {
 public:
  template <typename T>
  void Add(const std::string& name, const std::vector<int64_t>& shape, const T* data) {
    FileTensor t;
    t.shape = shape;
    if constexpr (std::is_same_v<T, float>) t.dtype = 0;
    else if constexpr (std::is_same_v<T, uint8_t>) t.dtype = 1;
    else if constexpr (std::is_same_v<T, int32_t>) t.dtype = 2;
    else if constexpr (std::is_same_v<T, double>) t.dtype = 3;
    else {
      static_assert(std::is_same_v<T, int64_t>, "unsupported tensor type");
      t.dtype = 4;
    }
    t.bytes.assign(reinterpret_cast<const char*>(data), reinterpret_cast<const char*>(data) + t.numel() * sizeof(T));
    tensors_.emplace_back(name, std::move(t));
  }
  void Write(const std::string& path) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write("QSTENSOR1\n", 10);
    const uint32_t count = static_cast<uint32_t>(tensors_.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& [name, t] : tensors_) {
      const uint32_t len = static_cast<uint32_t>(name.size()), rank = static_cast<uint32_t>(t.shape.size());
      out.write(reinterpret_cast<const char*>(&len), 4);
      out.write(name.data(), len);
      out.write(reinterpret_cast<const char*>(&t.dtype), 1);
      out.write(reinterpret_cast<const char*>(&rank), 4);
      out.write(reinterpret_cast<const char*>(t.shape.data()), 8 * rank);
      out.write(t.bytes.data(), static_cast<std::streamsize>(t.bytes.size()));
    }
    if (!out) throw std::runtime_error("cannot write " + path);
  }

 private:
  std::vector<std::pair<std::string, FileTensor>> tensors_;
};

}  // namespace qs::testing
