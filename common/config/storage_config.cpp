#include "common/config/storage_config.h"

#include "common/config/text_config.h"

namespace qs {

void ValidateStorage(const StorageConfig& storage) { RequireRange("storage.rotate_mb", storage.rotate_mb(), 1, 65536); }

}  // namespace qs
