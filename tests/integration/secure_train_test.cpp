// qs-train --secure on loopback, as the README runs it: the launcher makes the run's keystore
// with qs-keys under <runs-dir>/<run>/keystore/, starts the learner and every actor with an
// identity of its own, and trains; a monitor with the keystore's monitor identity sees the
// metrics, one without credentials sees nothing of the run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/integration/process.h"
#include "tests/integration/run_helpers.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST(SecureTrainTest, QsTrainSecureGivesEveryProcessItsIdentityAndOutsidersSeeNothing) {
  const io::TempDir tmp(::testing::Test::HasFailure);
  const fs::path dir(tmp.path());
  const uint32_t domain = testing::DomainAt(40);  // offsets 40..49: this suite's
  const std::string run = "it-sectrain-" + std::to_string(getpid()), D = std::to_string(domain);
  testing::KillChildrenOnExit children;
  std::ofstream(dir / "tiny.pbtxt") << testing::TinyRunConfig(run, domain, 64 * 100000);
  const fs::path run_dir = dir / "runs" / run, keystore = run_dir / "keystore";
  const pid_t train = children.Add(testing::Spawn({QS_TRAIN_BIN, "--config", (dir / "tiny.pbtxt").string(), "--runs-dir",
                                                   (dir / "runs").string(), "--secure", "--actors", "2", "--envs", "1"},
                                                  (dir / "train.log").string()));
  // The keystore is made before any child starts.
  for (int i = 0; i < 300 && !fs::exists(keystore / "identities/actor-1/permissions.p7s"); ++i) {
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(fs::exists(keystore / "identities/actor-1/permissions.p7s")) << testing::ReadText(dir / "train.log");

  // The monitor identity reads the metrics; a monitor without credentials gets none, and never
  // falls back to something else: it reports that nothing came.
  const pid_t secured = children.Add(testing::Spawn({QS_MONITOR_BIN, "--run", run, "--domain", D, "--keystore",
                                                     keystore.string(), "--once", "--timeout", "60"},
                                                    (dir / "monitor.log").string()));
  const pid_t outsider = children.Add(testing::Spawn(
      {QS_MONITOR_BIN, "--run", run, "--domain", D, "--once", "--timeout", "8"}, (dir / "outsider.log").string()));
  const int secured_status = testing::WaitExit(secured, 70s);
  const int outsider_status = testing::WaitExit(outsider, 30s);
  EXPECT_TRUE(WIFEXITED(secured_status) && WEXITSTATUS(secured_status) == 0) << testing::ReadText(dir / "monitor.log");
  EXPECT_NE(testing::ReadText(dir / "monitor.log").find("\"topic\": \"qs/metrics\""), std::string::npos)
      << testing::ReadText(dir / "monitor.log");
  EXPECT_TRUE(WIFEXITED(outsider_status) && WEXITSTATUS(outsider_status) == 1) << testing::ReadText(dir / "outsider.log");
  EXPECT_NE(testing::ReadText(dir / "outsider.log").find("no metrics from run"), std::string::npos)
      << testing::ReadText(dir / "outsider.log");

  // SIGTERM: the learner checkpoints, qs-train exits 0. Every child ran as its own identity.
  kill(train, SIGTERM);
  const int status = testing::WaitExit(train, 60s);
  ASSERT_NE(status, -1) << "qs-train did not stop on SIGTERM";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::ReadText(dir / "train.log");
  EXPECT_NE(testing::ReadText(run_dir / "logs/learner.log").find("DDS Security: identity learner of keystore"),
            std::string::npos);
  for (const char* actor : {"actor-0", "actor-1"}) {
    EXPECT_NE(testing::ReadText(run_dir / "logs" / (std::string(actor) + ".log"))
                  .find(std::string("DDS Security: identity ") + actor + " of keystore"),
              std::string::npos)
        << actor;
  }
  EXPECT_TRUE(fs::exists(run_dir / "checkpoints" / "weights.pb"));
}

}  // namespace
}  // namespace qs
