// Validation of the storage section of a run config (proto/storage_config.proto).
#pragma once

#include "proto/storage_config.pb.h"

namespace qs {

// ConfigError naming the field: storage.rotate_mb in 1 .. 65536.
void ValidateStorage(const StorageConfig& storage);

}  // namespace qs
