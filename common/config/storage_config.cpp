#include "common/config/storage_config.h"

#include "common/config/text_config.h"

namespace qs {

void ValidateStorage(const StorageConfig& storage) {
  RequireRange("storage.rotate_mb", storage.rotate_mb(), 1, 65536);
  RequireRange("storage.max_gb", storage.max_gb(), 0.0, 1e6);
  // Below two files the limit cannot be kept: the file being written alone may reach rotate_mb.
  const double min_gb = 2.0 * storage.rotate_mb() * 1048576.0 / 1e9;
  Require(storage.max_gb() == 0 || storage.max_gb() >= min_gb, "storage.max_gb", storage.max_gb(),
          "0 (no limit) or at least two files of storage.rotate_mb (" + std::to_string(min_gb) + " GB)");
}

}  // namespace qs
