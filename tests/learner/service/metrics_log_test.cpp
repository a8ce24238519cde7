// The run folder, the metrics log (one JSON line per update plus TensorBoard scalars) and the
// episode window, in one process: files written and read back.
#include "learner/service/metrics_log.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/text_config.h"
#include "common/error.h"
#include "learner/service/run_folder.h"
#include "common/io/temp_dir.h"
#include "proto/config.pb.h"

namespace qs {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(RunFolderTest, CreatesTheLayoutAndWritesTheConfig) {
  io::TempDir tmp;
  RunConfig cfg;
  cfg.set_run_id("folder-test");
  cfg.mutable_ppo()->set_n_epochs(3);
  const RunFolder f = RunFolder::Create(tmp / "runs/folder-test", cfg);
  EXPECT_TRUE(fs::is_directory(f.checkpoints()));
  RunConfig back;
  LoadConfigFile(f.config(), &back);
  EXPECT_EQ(back.run_id(), "folder-test");
  EXPECT_EQ(back.ppo().n_epochs(), 3);
  EXPECT_EQ(f.weights(), tmp / "runs/folder-test/checkpoints/weights.pb");
}

TEST(RunFolderTest, AnUnwritableFolderIsAnIoErrorNamingIt) {
  io::TempDir tmp;
  std::ofstream(tmp / "file") << "x";  // a file where a folder should go
  try {
    RunFolder::Create(tmp / "file/run", RunConfig{});
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(tmp / "file/run"), std::string::npos) << e.what();
  }
}

TEST(EpisodeWindowTest, MeansOfTheEpisodesSinceTheLastClear) {
  EpisodeWindow w;
  EpisodeStats empty;
  w.Fill(&empty);
  EXPECT_EQ(empty.episodes(), 0u);
  EXPECT_FALSE(empty.has_mean_return());
  w.Add(10.0, true, 0.02, 1, 100);
  EpisodeSummary s;
  s.set_episode_return(20.0f);
  s.set_success(false);
  s.set_final_entropy(0.3f);
  s.set_invalid_actions(5);
  s.set_steps(512);
  w.Add(s);
  EpisodeStats st;
  w.Fill(&st);
  EXPECT_EQ(st.episodes(), 2u);
  EXPECT_FLOAT_EQ(st.mean_return(), 15.0f);
  EXPECT_FLOAT_EQ(st.success_rate(), 0.5f);
  EXPECT_FLOAT_EQ(st.mean_final_entropy(), 0.16f);
  EXPECT_FLOAT_EQ(st.mean_invalid_actions(), 3.0f);
  EXPECT_FLOAT_EQ(st.mean_steps(), 306.0f);
  w.Clear();
  EXPECT_EQ(w.count(), 0u);
}

TEST(MetricsLogTest, OneJsonLinePerUpdateAppendedAcrossSessionsAndTensorBoardEvents) {
  io::TempDir tmp;
  const RunFolder f = RunFolder::Create(tmp / "run", RunConfig{});
  TrainingMetrics m;
  m.set_update(1);
  m.set_env_steps(8192);
  m.set_policy_version(1);
  m.set_grad_norm(12.5f);
  m.mutable_episodes()->set_episodes(3);
  m.mutable_episodes()->set_success_rate(0.5f);
  m.mutable_dropped()->set_stale(2);
  {
    MetricsLog log(f, std::nullopt);
    log.Write(m);
  }
  {
    MetricsLog log(f, 8192);  // a resumed session appends
    m.set_update(2);
    m.set_env_steps(16384);
    log.Write(m);
  }
  const auto lines = Lines(f.metrics());
  ASSERT_EQ(lines.size(), 2u);
  // Each line parses back, through the message's descriptor, to the message written (every
  // field printed: unset and default compare equal).
  TrainingMetrics first = m;
  first.set_update(1);
  first.set_env_steps(8192);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equivalent(ParseMetricsLine(lines[0], "line 1"), first)) << lines[0];
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equivalent(ParseMetricsLine(lines[1], "line 2"), m)) << lines[1];
  const TrainingMetrics second = ParseMetricsLine(lines[1], "line 2");
  EXPECT_EQ(second.update(), 2u);
  EXPECT_EQ(second.env_steps(), 16384);
  EXPECT_FLOAT_EQ(second.grad_norm(), 12.5f);
  EXPECT_FLOAT_EQ(second.episodes().success_rate(), 0.5f);
  EXPECT_EQ(second.dropped().stale(), 2u);
  EXPECT_EQ(ReadMetricsFile(f.metrics()).size(), 2u);
  int event_files = 0;
  for (const auto& e : fs::directory_iterator(f.tensorboard())) event_files += fs::file_size(e.path()) > 0;
  EXPECT_EQ(event_files, 2);  // one per session
}

// metrics.jsonl carries every field of TrainingMetrics and of the messages every line has, by
// proto name, whatever its value (a reader never meets a missing key); validation only where set.
TEST(MetricsLogTest, EveryLineCarriesEveryFieldByItsProtoName) {
  TrainingMetrics m;
  m.set_update(3);
  google::protobuf::Struct doc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(ToMetricsLine(m), &doc).ok());
  const google::protobuf::Descriptor* d = TrainingMetrics::descriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* field = d->field(i);
    if (field->name() == "validation" || field->name() == "return_stats") {
      // No validation result, or no return scaling: no key.
      EXPECT_EQ(doc.fields().count(field->name()), 0u) << field->name();
      continue;
    }
    ASSERT_EQ(doc.fields().count(field->name()), 1u) << field->name();
    if (field->type() != google::protobuf::FieldDescriptor::TYPE_MESSAGE) continue;
    const auto& inner = doc.fields().at(field->name()).struct_value();
    for (int j = 0; j < field->message_type()->field_count(); ++j)
      EXPECT_EQ(inner.fields().count(field->message_type()->field(j)->name()), 1u)
          << field->name() << "." << field->message_type()->field(j)->name();
  }
  m.mutable_validation()->set_policy_version(40);
  m.mutable_validation()->set_success_256(0.625f);
  const TrainingMetrics back = ParseMetricsLine(ToMetricsLine(m), "line");
  EXPECT_EQ(back.validation().policy_version(), 40u);
  EXPECT_FLOAT_EQ(back.validation().success_256(), 0.625f);
}

TEST(MetricsLogTest, ALineThatIsNotMetricsIsAnErrorNamingWhere) {
  io::TempDir tmp;
  const std::string path = tmp / "metrics.jsonl";
  std::ofstream(path) << ToMetricsLine(TrainingMetrics{}) << "\n\n{\"update\": 1, \"episodes\": 16}\n";
  try {
    ReadMetricsFile(path);
    FAIL() << "the old flat format was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: not a TrainingMetrics JSON line"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseMetricsLine("not json", "x"), IoError);
  EXPECT_THROW(ReadMetricsFile(tmp / "missing.jsonl"), IoError);
}

TEST(MetricsLogTest, FillUpdateStatsCopiesTheUpdatesFigures) {
  UpdateStats s;
  s.version = 7;
  s.env_steps = 57344;
  s.loss = 1.5;
  s.value_loss = 2.5;
  s.approx_kl = 0.01;
  s.learning_rate = 2.5e-4;
  s.samples_per_s = 900;
  s.reward_scale = 0.125;
  TrainingMetrics m;
  FillUpdateStats(s, &m);
  EXPECT_EQ(m.policy_version(), 7u);
  EXPECT_EQ(m.env_steps(), 57344);
  EXPECT_FLOAT_EQ(m.loss(), 1.5f);
  EXPECT_FLOAT_EQ(m.value_loss(), 2.5f);
  EXPECT_FLOAT_EQ(m.approx_kl(), 0.01f);
  EXPECT_FLOAT_EQ(m.learning_rate(), 2.5e-4f);
  EXPECT_FLOAT_EQ(m.samples_per_s(), 900.0f);
  EXPECT_FLOAT_EQ(m.reward_scale(), 0.125f);
  EXPECT_FALSE(m.has_return_stats());  // without ppo.normalize_reward
  s.return_stats.emplace();
  s.return_stats->set_count(57344);
  s.return_stats->set_m2(3.25);
  FillUpdateStats(s, &m);
  EXPECT_EQ(m.return_stats().count(), 57344);
  EXPECT_EQ(m.return_stats().m2(), 3.25);
}

}  // namespace
}  // namespace qs
