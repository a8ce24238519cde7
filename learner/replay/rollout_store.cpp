#include "learner/replay/rollout_store.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <vector>

#include "common/config/text_config.h"
#include "common/error.h"
#include "common/io/record_file.h"
#include "proto/rollout_record.pb.h"

namespace qs {
namespace {

void AppendVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

std::string UtcStamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

}  // namespace

RolloutStoreOptions StoreOptionsFor(const RunConfig& run, const std::string& dir, const std::string& writer) {
  RolloutStoreOptions o;
  o.dir = dir;
  o.rotate_bytes = static_cast<uint64_t>(run.storage().rotate_mb()) << 20;
  o.writer = writer;
  o.run = run;
  o.max_bytes = static_cast<uint64_t>(run.storage().max_gb() * 1e9);
  return o;
}

RolloutStore::RolloutStore(RolloutStoreOptions options) : opt_(std::move(options)) {
  status_.set_enabled(true);
  status_.set_active(true);
  status_.set_dir(opt_.dir);
}

RolloutStore::~RolloutStore() = default;

void RolloutStore::Fail(const std::string& error) {
  status_.set_active(false);
  status_.set_error(error);
  // The file stays under its temporary name: its last record may be torn, so it must not look
  // complete. Closing it here (not at exit) releases the descriptor now.
  if (file_) bytes_done_ += file_->bytes();
  try {
    file_.reset();
  } catch (...) {
  }
  status_.set_bytes(bytes_done_);
  spdlog::error("rollout recording stopped, training goes on: {}", error);
}

void RolloutStore::Open() {
  std::error_code ec;
  std::filesystem::create_directories(opt_.dir, ec);
  if (ec) throw IoError("cannot create " + opt_.dir + ": " + ec.message());
  char seq[16];
  std::snprintf(seq, sizeof seq, "%05d", sequence_++);
  const std::string name = opt_.dir + "/" + opt_.writer + "-" + UtcStamp() + "-" + std::to_string(getpid()) + "-" + seq +
                           kRolloutFileSuffix;
  file_ = std::make_unique<io::RecordWriter>(name, name + ".tmp", /*exclusive=*/true);
  RolloutRecord first;
  *first.mutable_run() = opt_.run;
  file_->Write(first.SerializeAsString());
}

void RolloutStore::Add(int kind, const google::protobuf::Message& message) {
  if (!status_.active()) return;
  try {
    if (!file_) Open();
    // The record is RolloutRecord{kind: message}, encoded by hand so that a MB-sized chunk is
    // serialised once, straight into the record, instead of being copied into a wrapper first.
    const size_t size = message.ByteSizeLong();
    buffer_.clear();
    AppendVarint((static_cast<uint64_t>(kind) << 3) | 2, &buffer_);  // length-delimited field
    AppendVarint(size, &buffer_);
    const size_t head = buffer_.size();
    buffer_.resize(head + size);
    message.SerializeWithCachedSizesToArray(reinterpret_cast<uint8_t*>(buffer_.data() + head));
    file_->Write(buffer_);
    // A crash of this process must not lose an accepted chunk: hand it to the kernel now (one
    // write(2) per record; fdatasync only when a file is finished).
    file_->Flush();
    if (kind == RolloutRecord::kChunk) status_.set_chunks(status_.chunks() + 1);
    if (kind == RolloutRecord::kEpisode) status_.set_episodes(status_.episodes() + 1);
    status_.set_bytes(bytes_done_ + file_->bytes());
    if (file_->bytes() >= opt_.rotate_bytes) Finish();
  } catch (const std::exception& e) {
    Fail(e.what());
  }
}

void RolloutStore::AddChunk(const RolloutChunk& chunk) { Add(RolloutRecord::kChunk, chunk); }

void RolloutStore::AddEpisode(const EpisodeSummary& episode) { Add(RolloutRecord::kEpisode, episode); }

void RolloutStore::Finish() {
  if (!file_ || !status_.active()) return;
  try {
    file_->Finish();
    bytes_done_ += file_->bytes();
    file_.reset();
    status_.set_files_finished(status_.files_finished() + 1);
    status_.set_bytes(bytes_done_);
    Prune();
  } catch (const std::exception& e) {
    Fail(e.what());
  }
}

void RolloutStore::Prune() {
  if (opt_.max_bytes == 0) return;
  namespace fs = std::filesystem;
  std::vector<std::string> finished;  // name order is write order (rollout_files.h)
  uint64_t total = 0;
  for (const auto& entry : fs::directory_iterator(opt_.dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.size() < 4 || name.compare(name.size() - 4, 4, kRolloutFileSuffix) != 0) continue;
    finished.push_back(entry.path().string());
    total += entry.file_size();
  }
  std::sort(finished.begin(), finished.end());
  // The next file may grow to rotate_bytes (plus its last record): leave room for it.
  for (size_t i = 0; i < finished.size() && total + opt_.rotate_bytes > opt_.max_bytes; ++i) {
    const uint64_t size = fs::file_size(finished[i]);
    fs::remove(finished[i]);
    total -= size;
    status_.set_files_removed(status_.files_removed() + 1);
    status_.set_bytes_removed(status_.bytes_removed() + size);
    spdlog::info("rollout store over storage.max_gb ({:.3f} GB): removed {} ({:.1f} MB); {} removed so far",
                 opt_.max_bytes / 1e9, finished[i], size / 1e6, status_.files_removed());
  }
}

}  // namespace qs
