# Durable files: CRC-32C, record files, TensorBoard event files (docs/design.md §2, docs/storage.md).
target_sources(qs_common PRIVATE crc32c.cpp posix_file.cpp record_file.cpp tensorboard.cpp)
