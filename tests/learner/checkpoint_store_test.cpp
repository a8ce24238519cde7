// CheckpointStore: a restored updater is bit-identical and its next update matches the
// uninterrupted one; damaged newest files are skipped for older good ones; pruning; bad files are
// one-line IoErrors naming the file.
#include "learner/checkpoint_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/nn/network_config.h"
#include "actor/env/batched_env.h"
#include "actor/service/rollout_collector.h"
#include "tests/learner/cue_memory_env.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using qs::io::TempDir;

RunConfig ToyRun(const std::string& precision = "fp32") {
  RunConfig run;
  run.set_run_id("ckpt-test");
  NetworkConfig* n = run.mutable_network();
  n->set_precision(precision);
  n->set_image_size(36);
  n->set_conv1_channels(2);
  n->set_conv2_channels(2);
  n->set_conv3_channels(2);
  n->set_encoder_features(4);
  n->set_action_features(16);
  n->set_lstm_hidden(16);
  n->set_head_hidden(16);
  PpoConfig* p = run.mutable_ppo();
  p->set_n_envs(8);
  p->set_n_steps(16);
  p->set_seq_len(8);
  p->set_minibatch_size(64);  // 2 minibatches per epoch: the shuffle matters
  p->set_lr_drop_steps(300);  // the schedule changes across the save
  return run;
}

// A learner as qs-learner builds one from a RunConfig.
struct Learner {
  nn::PolicyNet net;
  PpoUpdater updater;
  explicit Learner(const RunConfig& run, uint64_t init_seed = 1)
      : net([&] {
          nn::PolicyNetConfig c = nn::FromProto(run.network());
          c.init_seed = init_seed;
          return c;
        }()),
        updater(run.ppo(), &net) {}
};

// Rollouts from a toy env, independent of the learners being compared.
struct Rollouts {
  nn::PolicyNet actor_net;
  BatchedEnv env{[] { return std::make_unique<testing::CueMemoryEnv>(4, 36); }, 8, 1, 0};
  RolloutCollector collector;
  std::vector<FinishedEpisode> finished;
  explicit Rollouts(const RunConfig& run) : actor_net(nn::FromProto(run.network())), collector(&env, &actor_net, 2) {}
  RolloutBatch Next() {
    RolloutBatch b;
    b.Allocate(8, 16, 8, 36, 9, 16);
    collector.Collect(&b, &finished);
    return b;
  }
};

bool SameBits(const float* a, const float* b, size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}
void Spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<std::string> Names(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) out.push_back(fs::path(p).filename().string());
  return out;
}

// Save after two updates, restore into a learner with other weights, and compare everything,
// then the next update of both.
void ExpectRestoreIsBitIdenticalAndTheNextUpdateMatches(const RunConfig& run) {
  TempDir dir;
  Rollouts data(run);
  Learner a(run);
  const RolloutBatch b1 = data.Next(), b2 = data.Next(), b3 = data.Next();
  ASSERT_FALSE(a.updater.Update(b1).skipped);
  ASSERT_FALSE(a.updater.Update(b2).skipped);
  Rng learner_rng(99);
  learner_rng.NextU64();
  LearnerState ls;
  ls.update_count = 2;
  ls.rng.emplace();
  learner_rng.GetState(ls.rng->data());

  CheckpointStore store(dir / "run/checkpoints", 3);
  const std::string path = store.Save(a.updater, run, ls);
  EXPECT_EQ(fs::path(path).filename().string(), "ckpt-000000000002.pb");

  Learner b(run, /*init_seed=*/12345);  // different initial weights: Restore must overwrite them all
  ASSERT_FALSE(SameBits(a.net.params(), b.net.params(), a.net.num_params()));
  const auto loaded = store.LoadLatest(&b.net.layout());
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->path, path);
  EXPECT_EQ(loaded->checkpoint.run().run_id(), "ckpt-test");
  EXPECT_TRUE(loaded->checkpoint.run().SerializeAsString() == run.SerializeAsString());
  EXPECT_GT(loaded->checkpoint.wall_time(), 1.6e9);
  const LearnerState back = Restore(loaded->checkpoint, &b.updater);

  const size_t P = static_cast<size_t>(a.net.num_params());
  EXPECT_TRUE(SameBits(a.net.params(), b.net.params(), P));
  EXPECT_TRUE(SameBits(a.updater.optimizer().m().data(), b.updater.optimizer().m().data(), P));
  EXPECT_TRUE(SameBits(a.updater.optimizer().v().data(), b.updater.optimizer().v().data(), P));
  EXPECT_EQ(b.updater.optimizer().step(), a.updater.optimizer().step());
  EXPECT_GT(b.updater.optimizer().step(), 0);
  EXPECT_EQ(b.updater.version(), 2u);
  EXPECT_EQ(b.updater.env_steps(), a.updater.env_steps());
  uint64_t sa[4], sb[4];
  a.updater.rng().GetState(sa);
  b.updater.rng().GetState(sb);
  EXPECT_TRUE(std::equal(sa, sa + 4, sb));
  EXPECT_EQ(b.updater.return_scale().count(), a.updater.return_scale().count());
  EXPECT_EQ(b.updater.return_scale().mean(), a.updater.return_scale().mean());
  EXPECT_EQ(b.updater.return_scale().variance(), a.updater.return_scale().variance());
  EXPECT_EQ(loaded->checkpoint.has_return_stats(), run.ppo().normalize_reward());
  EXPECT_EQ(back.update_count, 2);
  ASSERT_TRUE(back.rng.has_value());
  EXPECT_EQ(*back.rng, *ls.rng);

  // The next update is the one the uninterrupted run makes: same shuffle, same learning rate
  // (the schedule crosses its drop at this update), same Adam step.
  const UpdateStats ua = a.updater.Update(b3);
  const UpdateStats ub = b.updater.Update(b3);
  ASSERT_FALSE(ua.skipped);
  ASSERT_FALSE(ub.skipped);
  EXPECT_EQ(ua.learning_rate, ub.learning_rate);
  EXPECT_EQ(ua.reward_scale, ub.reward_scale);
  EXPECT_EQ(ua.loss, ub.loss);
  EXPECT_EQ(ub.version, 3u);
  EXPECT_TRUE(SameBits(a.net.params(), b.net.params(), P));
  EXPECT_TRUE(SameBits(a.updater.optimizer().v().data(), b.updater.optimizer().v().data(), P));
}

TEST(CheckpointStoreTest, RestoreIsBitIdenticalAndTheNextUpdateMatches) {
  ExpectRestoreIsBitIdenticalAndTheNextUpdateMatches(ToyRun());
}

// With reward normalisation: the return statistics are in the checkpoint, so the resumed run
// scales the next batch's rewards exactly as the uninterrupted one.
TEST(CheckpointStoreTest, ReturnStatisticsAreRestoredAndTheNextUpdateMatches) {
  RunConfig run = ToyRun();
  run.mutable_ppo()->set_normalize_reward(true);
  ExpectRestoreIsBitIdenticalAndTheNextUpdateMatches(run);
}

// In bf16 too: the checkpoint holds fp32 parameters, and the restored network rounds its bf16
// copy from them exactly as the uninterrupted one did.
TEST(CheckpointStoreTest, Bf16RestoreIsBitIdenticalAndTheNextUpdateMatches) {
  if (!nn::CpuHasBf16()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const RunConfig run = ToyRun("bf16");
  ASSERT_EQ(Learner(run).net.precision(), nn::Precision::kBf16);
  ExpectRestoreIsBitIdenticalAndTheNextUpdateMatches(run);
}

// A run may change precision at a resume (qs-train --resume --set network.precision=bf16): the
// checkpoint's fp32 state lands bit for bit, and the next update trains from it.
TEST(CheckpointStoreTest, AnFp32CheckpointResumesInBf16) {
  if (!nn::CpuHasBf16()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  TempDir dir;
  const RunConfig fp32 = ToyRun(), bf16 = ToyRun("bf16");
  Rollouts data(fp32);
  Learner a(fp32);
  const RolloutBatch b1 = data.Next(), b2 = data.Next();
  ASSERT_FALSE(a.updater.Update(b1).skipped);
  LearnerState ls;
  ls.update_count = 1;
  CheckpointStore store(dir / "run/checkpoints", 3);
  store.Save(a.updater, fp32, ls);
  Learner b(bf16, /*init_seed=*/12345);
  ASSERT_EQ(b.net.precision(), nn::Precision::kBf16);
  const auto loaded = store.LoadLatest(&b.net.layout());
  ASSERT_TRUE(loaded.has_value());
  Restore(loaded->checkpoint, &b.updater);
  const size_t P = static_cast<size_t>(a.net.num_params());
  EXPECT_TRUE(SameBits(a.net.params(), b.net.params(), P));
  EXPECT_TRUE(SameBits(a.updater.optimizer().v().data(), b.updater.optimizer().v().data(), P));
  const UpdateStats ua = a.updater.Update(b2), ub = b.updater.Update(b2);
  ASSERT_FALSE(ub.skipped) << ub.skip_reason;
  EXPECT_EQ(ub.version, 2u);
  // The same update in the other precision: close, not equal.
  EXPECT_NE(ua.loss, ub.loss);
  EXPECT_NEAR(ub.loss, ua.loss, 0.05 * std::abs(ua.loss) + 1e-3);
}

TEST(CheckpointStoreTest, WithoutTheShuffleStateTheNextUpdateWouldDiffer) {
  // Guards the previous test: if the random stream did not matter, it would prove nothing.
  const RunConfig run = ToyRun();
  Rollouts data(run);
  Learner a(run), b(run);
  const RolloutBatch b1 = data.Next(), b2 = data.Next();
  a.updater.Update(b1);
  const Checkpoint c = MakeCheckpoint(a.updater, run, {});
  Restore(c, &b.updater);
  b.updater.rng().Seed(777);
  a.updater.Update(b2);
  b.updater.Update(b2);
  EXPECT_FALSE(SameBits(a.net.params(), b.net.params(), a.net.num_params()));
}

TEST(CheckpointStoreTest, FileIsAPlainProtobufWithItsChecksumLast) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Learner a(run);
  CheckpointStore store(dir.path(), 1);
  const std::string bytes = Slurp(store.Save(a.updater, run));
  Checkpoint parsed;
  ASSERT_TRUE(parsed.ParseFromString(bytes));  // protoc --decode=qs.Checkpoint reads it too
  EXPECT_TRUE(parsed.has_file_crc32c());
  EXPECT_EQ(parsed.weights().parameters_size(), a.net.num_params());
  EXPECT_EQ(parsed.adam().m_size(), a.net.num_params());
  EXPECT_EQ(parsed.updater_rng().s_size(), 4);
  EXPECT_FALSE(parsed.has_learner_rng());
}

TEST(CheckpointStoreTest, KeepsTheNewestKeepLastAndNoTemporaries) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Rollouts data(run);
  Learner a(run);
  CheckpointStore store(dir.path(), 2);
  Spit(dir / "ckpt-000000000000.pb.tmp", "left by a crash");
  Spit(dir / "notes.txt", "not ours");
  for (int i = 0; i < 4; ++i) {
    a.updater.Update(data.Next());
    store.Save(a.updater, run, {i + 1, std::nullopt});
  }
  EXPECT_EQ(Names(store.List()), (std::vector<std::string>{"ckpt-000000000004.pb", "ckpt-000000000003.pb"}));
  EXPECT_FALSE(fs::exists(dir / "ckpt-000000000000.pb.tmp"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir / "ckpt-000000000004.pb.tmp"));
  EXPECT_EQ(store.LoadLatest()->checkpoint.update_count(), 4);
}

TEST(CheckpointStoreTest, DamagedNewestIsSkippedForThePreviousOne) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Rollouts data(run);
  Learner a(run);
  CheckpointStore store(dir.path(), 5);
  std::vector<std::string> paths;
  for (int i = 0; i < 3; ++i) {
    a.updater.Update(data.Next());
    paths.push_back(store.Save(a.updater, run, {i + 1, std::nullopt}));
  }
  // Newest: truncated (a partial copy). Second: one flipped bit in the middle (bit rot).
  fs::resize_file(paths[2], fs::file_size(paths[2]) / 2);
  std::string mid = Slurp(paths[1]);
  mid[mid.size() / 2] ^= 0x04;
  Spit(paths[1], mid);

  std::vector<std::string> skipped;
  const auto loaded = store.LoadLatest(&a.net.layout(), &skipped);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->path, paths[0]);
  EXPECT_EQ(loaded->checkpoint.policy_version(), 1u);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find(paths[2]), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[1].find(paths[1]), std::string::npos) << skipped[1];
  EXPECT_NE(skipped[1].find("checksum mismatch"), std::string::npos) << skipped[1];

  // All damaged: nothing to resume from.
  fs::resize_file(paths[0], 10);
  skipped.clear();
  EXPECT_FALSE(store.LoadLatest(nullptr, &skipped).has_value());
  EXPECT_EQ(skipped.size(), 3u);
}

TEST(CheckpointStoreTest, PruningSparesTheNewFileWhenAHigherDamagedOneExists) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Rollouts data(run);
  Learner a(run);
  CheckpointStore store(dir.path(), 1);
  Spit(dir / "ckpt-000000000009.pb", "damaged newest, from before a crash");
  a.updater.Update(data.Next());
  a.updater.Update(data.Next());
  store.Save(a.updater, run);  // version 2 after resuming from an older checkpoint
  EXPECT_EQ(Names(store.List()), (std::vector<std::string>{"ckpt-000000000009.pb", "ckpt-000000000002.pb"}));
  a.updater.Update(data.Next());
  store.Save(a.updater, run);
  EXPECT_EQ(Names(store.List()), (std::vector<std::string>{"ckpt-000000000009.pb", "ckpt-000000000003.pb"}));
  EXPECT_EQ(store.LoadLatest()->checkpoint.policy_version(), 3u);
}

TEST(CheckpointStoreTest, SavingTheSameVersionAgainReplacesIt) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Learner a(run);
  CheckpointStore store(dir.path(), 3);
  store.Save(a.updater, run, {1, std::nullopt});
  store.Save(a.updater, run, {2, std::nullopt});  // a skipped update: same version, new counters
  EXPECT_EQ(store.List().size(), 1u);
  EXPECT_EQ(store.LoadLatest()->checkpoint.update_count(), 2);
}

TEST(CheckpointStoreTest, EmptyFolderHasNoCheckpoint) {
  TempDir dir;
  CheckpointStore store(dir / "new/checkpoints", 2);
  EXPECT_TRUE(fs::is_directory(dir / "new/checkpoints"));
  EXPECT_FALSE(store.LoadLatest().has_value());
  EXPECT_THROW(CheckpointStore(dir.path(), 0), ConfigError);
}

TEST(CheckpointStoreTest, BadFilesAreOneLineIoErrorsNamingTheFile) {
  TempDir dir;
  const RunConfig run = ToyRun();
  Learner a(run);
  const std::string good = CheckpointStore(dir.path(), 1).Save(a.updater, run);
  auto message = [](auto&& fn) -> std::string {
    try {
      fn();
    } catch (const IoError& e) {
      return e.what();
    }
    return "no error";
  };
  auto check = [&](const std::string& path, const std::string& what, const nn::ParamLayout* layout = nullptr) {
    const std::string m = message([&] { ReadCheckpointFile(path, layout); });
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  };
  check(dir / "missing.pb", "cannot open");
  Spit(dir / "empty.pb", "");
  check(dir / "empty.pb", "no checksum");
  Spit(dir / "text.pb", "this is not a checkpoint at all");
  check(dir / "text.pb", "no checksum");
  std::string flipped = Slurp(good);
  flipped[100] ^= 1;
  Spit(dir / "flipped.pb", flipped);
  check(dir / "flipped.pb", "checksum mismatch");
  // A valid checkpoint for a different network.
  RunConfig wide = run;
  wide.mutable_network()->set_head_hidden(32);
  Learner other(wide);
  check(good, "layout hash", &other.net.layout());
  // A valid file whose content is inconsistent (written by a buggy tool): the checks still run.
  Checkpoint c = MakeCheckpoint(a.updater, run, {});
  c.mutable_adam()->mutable_v()->RemoveLast();
  Spit(dir / "short.pb", EncodeCheckpointFile(c));
  check(dir / "short.pb", "adam.v has");
}

TEST(CheckpointStoreTest, CheckCheckpointNamesEachInconsistency) {
  const RunConfig run = ToyRun();
  Learner a(run);
  const Checkpoint good = MakeCheckpoint(a.updater, run, {3, std::array<uint64_t, 4>{1, 2, 3, 4}});
  std::string detail = "stale";
  EXPECT_EQ(CheckCheckpoint(good, nullptr, &detail), CheckpointProblem::kNone);
  EXPECT_EQ(detail, "");
  EXPECT_EQ(CheckCheckpoint(good, &a.net.layout(), &detail), CheckpointProblem::kNone) << detail;
  // The description of the first problem (each edit also names its part, below).
  auto broken = [&](auto&& edit) {
    Checkpoint c = good;
    edit(c);
    std::string why;
    EXPECT_NE(CheckCheckpoint(c, nullptr, &why), CheckpointProblem::kNone);
    return why;
  };
  auto part = [&](auto&& edit) {
    Checkpoint c = good;
    edit(c);
    std::string why;
    return CheckCheckpoint(c, nullptr, &why);
  };
  EXPECT_EQ(part([](Checkpoint& c) { c.mutable_adam()->set_v(7, -1.0f); }), CheckpointProblem::kOptimizer);
  EXPECT_EQ(part([](Checkpoint& c) { c.set_policy_version(9); }), CheckpointProblem::kCounters);
  EXPECT_EQ(part([](Checkpoint& c) { c.mutable_updater_rng()->clear_s(); }), CheckpointProblem::kRandomState);
  EXPECT_EQ(part([](Checkpoint& c) { c.clear_run(); }), CheckpointProblem::kRunConfig);
  EXPECT_EQ(part([](Checkpoint& c) { c.mutable_weights()->set_layout_hash(1); }), CheckpointProblem::kWeights);
  EXPECT_EQ(part([](Checkpoint& c) { c.mutable_return_stats()->set_count(-1); }), CheckpointProblem::kReturnStats);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_adam()->set_v(7, -1.0f); }).find("adam.v value 7"), std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_adam()->set_m(0, std::nanf("")); }).find("adam.m value 0"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_weights()->set_parameters(5, INFINITY); }).find("not finite"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.set_policy_version(9); }).find("policy_version 9"), std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_updater_rng()->clear_s(); }).find("updater_rng has 0 words"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) {
              for (int i = 0; i < 4; ++i) c.mutable_learner_rng()->set_s(i, 0);
            }).find("learner_rng is all zero"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.clear_run(); }).find("no run config"), std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_return_stats()->set_m2(-1); }).find("return_stats count or m2 below 0"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_return_stats()->set_mean(std::nan("")); }).find("return_stats not finite"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_weights()->mutable_layout(1)->set_name(c.weights().layout(0).name()); })
                .find("appears twice"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_weights()->mutable_layout(0)->set_shape(0, -4); })
                .find("impossible shape"),
            std::string::npos);
  EXPECT_NE(broken([](Checkpoint& c) { c.mutable_weights()->set_layout_hash(1); }).find("layout hash"),
            std::string::npos);
}

TEST(CheckpointStoreTest, RestoreIntoAnotherNetworkChangesNothing) {
  const RunConfig run = ToyRun();
  Learner a(run);
  RunConfig wide = run;
  wide.mutable_network()->set_head_hidden(32);
  Learner other(wide);
  const std::vector<float> before(other.net.params(), other.net.params() + other.net.num_params());
  EXPECT_THROW(Restore(MakeCheckpoint(a.updater, run, {}), &other.updater), nn::LayoutError);
  EXPECT_TRUE(SameBits(before.data(), other.net.params(), before.size()));
  EXPECT_EQ(other.updater.version(), 0u);
}

}  // namespace
}  // namespace qs
