// Record files (rollouts/, TensorBoard event files) as found on disk after any damage: the
// reader must return only records whose CRCs hold, report the rest, and never allocate more than
// its max_record_bytes (bounded here to 1 MiB, as -rss_limit_mb checks). Each good record is
// also parsed as the rollout store's RolloutRecord.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/error.h"
#include "common/io/record_file.h"
#include "proto/rollout_record.pb.h"
#include "common/io/temp_dir.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One file per fuzzing process, rewritten for each input, in a folder removed at exit.
  static const qs::io::TempDir dir;
  static const std::string path = dir / "input.rec";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    qs::io::RecordReader reader(path, 1 << 20);
    std::string record;
    uint64_t bytes = 0;
    while (reader.Next(&record)) {
      bytes += record.size();
      if (bytes > size) __builtin_trap();  // more data out than went in
      qs::RolloutRecord r;
      (void)r.ParseFromString(record);
    }
  } catch (const qs::IoError&) {
  }
  return 0;
}
