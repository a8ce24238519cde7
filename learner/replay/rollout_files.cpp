#include "learner/replay/rollout_files.h"

#include <algorithm>
#include <filesystem>

#include "common/error.h"
#include "learner/replay/rollout_store.h"

namespace qs {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool IsUnfinishedRolloutFile(const std::string& path) { return EndsWith(path, ".tmp"); }

std::vector<std::string> ListRolloutFiles(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const std::string finished = kRolloutFileSuffix, unfinished = std::string(kRolloutFileSuffix) + ".tmp";
  for (const std::string& p : paths) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (ec || !fs::exists(st)) throw IoError(p + ": no such file or folder");
    if (!fs::is_directory(st)) {
      out.push_back(p);
      continue;
    }
    std::vector<std::string> in_dir;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && (EndsWith(name, finished) || EndsWith(name, unfinished))) in_dir.push_back(e.path().string());
    }
    if (ec) throw IoError("cannot list " + p + ": " + ec.message());
    if (in_dir.empty()) throw IoError(p + ": no rollout files (*" + finished + ", *" + unfinished + ") in this folder");
    std::sort(in_dir.begin(), in_dir.end());
    out.insert(out.end(), in_dir.begin(), in_dir.end());
  }
  return out;
}

RolloutFileReader::RolloutFileReader(const std::string& path) : reader_(path) {}

void RolloutFileReader::TakeReaderProblems() {
  const auto& p = reader_.problems();
  for (; reader_problems_seen_ < p.size(); ++reader_problems_seen_) problems_.push_back(p[reader_problems_seen_]);
}

bool RolloutFileReader::Next(RolloutRecord* record) {
  while (true) {
    const bool got = reader_.Next(&data_);
    TakeReaderProblems();
    if (!got) return false;
    // A record whose CRCs hold but whose bytes are not a RolloutRecord was written by something
    // else (or by a future version with a kind this one does not know): skipped like damage.
    if (record->ParseFromString(data_) && record->kind_case() != RolloutRecord::KIND_NOT_SET) return true;
    problems_.push_back({reader_.record_offset(), io::kRecordHeaderSize + data_.size() + io::kRecordFooterSize,
                         "not a rollout record (checksums hold, but it does not parse as a qs.RolloutRecord with a kind)"});
  }
}

}  // namespace qs
