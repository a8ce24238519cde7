#include "common/io/tensorboard.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "common/error.h"
#include "proto/tensorboard.pb.h"

namespace qs::io {
namespace {

std::string HostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return buf;
}

double Resolve(double wall_time) { return wall_time < 0 ? TensorBoardWriter::Now() : wall_time; }

}  // namespace

double TensorBoardWriter::Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

TensorBoardWriter::TensorBoardWriter(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create folder " + dir + ": " + ec.message());
  const double now = Now();
  const std::string base = (std::filesystem::path(dir) / ("events.out.tfevents." +
                                                          std::to_string(static_cast<int64_t>(now)) + "." +
                                                          HostName()))
                               .string();
  // Exclusive creation: a second writer in the same second must not truncate the first's file.
  for (int k = 0; !writer_; ++k) {
    const std::string path = k == 0 ? base : base + "." + std::to_string(k);
    try {
      writer_ = std::make_unique<RecordWriter>(path, path, /*exclusive=*/true);
    } catch (const IoError&) {
      if (!std::filesystem::exists(path) || k >= 1000) throw;
    }
  }
  tb::Event e;
  e.set_wall_time(now);
  e.set_file_version("brain.Event:2");
  Write(e.SerializeAsString());
  // The file's name must survive a power cut too, or TensorBoard loses the whole file.
  writer_->Sync();
  SyncDir(dir);
}

TensorBoardWriter::~TensorBoardWriter() {
  try {
    Close();
  } catch (const IoError&) {
    // Destructors cannot report; every record was already flushed when it was added.
  }
}

void TensorBoardWriter::Write(const std::string& bytes) {
  writer_->Write(bytes);
  writer_->Flush();
}

void TensorBoardWriter::AddScalar(const std::string& tag, int64_t step, float value, double wall_time) {
  AddScalars(step, {{tag, value}}, wall_time);
}

void TensorBoardWriter::AddScalars(int64_t step, const std::vector<std::pair<std::string, float>>& values,
                                   double wall_time) {
  tb::Event e;
  e.set_wall_time(Resolve(wall_time));
  e.set_step(step);
  tb::Summary* s = e.mutable_summary();
  for (const auto& [tag, v] : values) {
    tb::Summary::Value* sv = s->add_value();
    sv->set_tag(tag);
    sv->set_simple_value(v);
  }
  Write(e.SerializeAsString());
}

void TensorBoardWriter::AddSessionStart(int64_t step, double wall_time) {
  tb::Event e;
  e.set_wall_time(Resolve(wall_time));
  e.set_step(step);
  e.mutable_session_log()->set_status(tb::SessionLog::START);
  Write(e.SerializeAsString());
}

void TensorBoardWriter::Close() {
  if (writer_) writer_->Finish();
}

}  // namespace qs::io
