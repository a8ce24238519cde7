// CheckKeystore and secured participants on keystores made by the real qs-keys: a good identity
// checks and gets in within its permissions; every kind of bad file is a ConfigError that names
// the file (docs/reliability.md, "Security").
#include "common/transport/keystore.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/transport/dds_check.h"
#include "common/transport/participant.h"
#include "common/transport/writer.h"
#include "tests/integration/process.h"
#include "common/io/temp_dir.h"

namespace qs {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void Write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary | std::ios::trunc) << s; }

// Two keystores made once for the suite (qs-keys takes about a second): "ks", the one under
// test, with an expired identity beside the good ones, and "other", a stranger's.
class KeystoreTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new io::TempDir();
    std::string out;
    ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "run", ks(), "--actors", "1", "--run", "kt"}, &out), 0) << out;
    ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "add", ks(), "actor-9", "--days", "-1"}, &out), 0) << out;
    ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "init", other(), "--run", "kt"}, &out), 0) << out;
    ASSERT_EQ(RunToCompletion({QS_KEYS_BIN, "add", other(), "actor-0"}, &out), 0) << out;
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static std::string ks() { return (*tmp_) / "ks"; }
  static std::string other() { return (*tmp_) / "other"; }
  // A copy of ks's identity `from` as identity `name`, for a test to damage.
  static fs::path Mutant(const std::string& name, const std::string& from = "actor-0") {
    const fs::path to = fs::path(ks()) / "identities" / name;
    fs::remove_all(to);
    fs::copy(fs::path(ks()) / "identities" / from, to, fs::copy_options::recursive);
    return to;
  }
  // The ConfigError of CheckKeystore for identity in keystore; "" if it passed.
  static std::string Error(const std::string& identity, const std::string& keystore = ks()) {
    try {
      CheckKeystore({keystore, identity});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  static io::TempDir* tmp_;
};
io::TempDir* KeystoreTest::tmp_ = nullptr;

TEST_F(KeystoreTest, EveryIdentityOfARunChecks) {
  for (const char* id : {"learner", "actor-0", "monitor", "replay", "recorder"}) EXPECT_EQ(Error(id), "") << id;
  const KeystoreFiles f = CheckKeystore({ks(), "actor-0"});
  EXPECT_EQ(f.certificate, fs::absolute(fs::path(ks()) / "identities/actor-0/cert.pem").lexically_normal().string());
  EXPECT_NE(SecurityPluginDir(), "");
}

TEST_F(KeystoreTest, ASecuredParticipantMayOpenOnlyWhatItsRoleAllows) {
  TransportConfig tc;
  tc.set_domain_id(200 + static_cast<uint32_t>(getpid() % 30));
  Participant actor(tc, "keystore-test", {ks(), "actor-0"});
  EXPECT_TRUE(actor.secured());
  Writer<RolloutChunk> chunks(actor, kRolloutTopic, "kt", "actor-0", tc);  // the actor's own topic
  try {
    Writer<PolicyWeights> weights(actor, kWeightsTopic, "kt", "actor-0", tc);
    FAIL() << "an actor identity opened a writer on qs/weights";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("Not Allowed By Security"), std::string::npos) << e.what();
  }
  try {  // the keystore was made for run kt: another run's partition is not granted either
    Writer<RolloutChunk> elsewhere(actor, kRolloutTopic, "another-run", "actor-0", tc);
    FAIL() << "an actor identity opened a writer outside its run's partition";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("Not Allowed By Security"), std::string::npos) << e.what();
  }
}

TEST_F(KeystoreTest, AMissingKeystoreIdentityOrFileIsNamed) {
  const std::string missing = (*tmp_) / "no-such-keystore";
  EXPECT_EQ(Error("actor-0", missing).rfind(missing + ": no such keystore folder", 0), 0u) << Error("actor-0", missing);
  const std::string e = Error("nobody");
  EXPECT_NE(e.find("identities/nobody: no such identity"), std::string::npos) << e;
  EXPECT_NE(e.find("it has: actor-0, actor-9, "), std::string::npos) << e;  // what it has
  EXPECT_NE(e.find("learner"), std::string::npos) << e;
  const fs::path m = Mutant("no-key");
  fs::remove(m / "key.pem");
  EXPECT_EQ(Error("no-key"), (m / "key.pem").string() + ": no such file (a keystore of qs-keys has it)");
}

TEST_F(KeystoreTest, ACertificateOfAnotherCaIsNamed) {
  const fs::path m = Mutant("foreign");
  fs::copy_file(fs::path(other()) / "identities/actor-0/cert.pem", m / "cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(fs::path(other()) / "identities/actor-0/key.pem", m / "key.pem", fs::copy_options::overwrite_existing);
  const std::string e = Error("foreign");
  EXPECT_EQ(e.rfind((m / "cert.pem").string() + ": not issued by this keystore's identity CA", 0), 0u) << e;
}

TEST_F(KeystoreTest, AnExpiredCertificateIsNamed) {
  const std::string e = Error("actor-9");
  EXPECT_EQ(e.rfind((fs::path(ks()) / "identities/actor-9/cert.pem").string() + ": certificate expired on ", 0), 0u)
      << e;
}

TEST_F(KeystoreTest, AKeyThatIsNotTheCertificatesIsNamed) {
  const fs::path m = Mutant("wrong-key");
  fs::copy_file(fs::path(ks()) / "identities/learner/key.pem", m / "key.pem", fs::copy_options::overwrite_existing);
  EXPECT_EQ(Error("wrong-key").rfind((m / "key.pem").string() + ": not the key of", 0), 0u) << Error("wrong-key");
}

TEST_F(KeystoreTest, UnsignedEditedOrForeignPermissionsAreNamed) {
  {  // the XML alone, unsigned
    const fs::path m = Mutant("unsigned");
    fs::copy_file(m / "permissions.xml", m / "permissions.p7s", fs::copy_options::overwrite_existing);
    EXPECT_EQ(Error("unsigned"), (m / "permissions.p7s").string() +
                                     ": not an S/MIME signed file (qs-keys signs it with openssl smime -sign)");
  }
  {  // an actor that grants itself qs/weights in its signed file
    const fs::path m = Mutant("edited");
    std::string p7s = Read(m / "permissions.p7s");
    const size_t at = p7s.find("<topic>qs/rollout</topic>");
    ASSERT_NE(at, std::string::npos);
    p7s.replace(at, 25, "<topic>qs/weights</topic>");
    Write(m / "permissions.p7s", p7s);
    const std::string e = Error("edited");
    EXPECT_EQ(e.rfind((m / "permissions.p7s").string() + ": signature does not verify against the permissions CA", 0), 0u)
        << e;
  }
  {  // permissions signed by another keystore's CA
    const fs::path m = Mutant("foreign-permissions");
    fs::copy_file(fs::path(other()) / "identities/actor-0/permissions.p7s", m / "permissions.p7s",
                  fs::copy_options::overwrite_existing);
    const std::string e = Error("foreign-permissions");
    EXPECT_EQ(e.rfind((m / "permissions.p7s").string() + ": signature does not verify", 0), 0u) << e;
  }
  {  // the learner's (validly signed) permissions beside an actor's certificate
    const fs::path m = Mutant("borrowed");
    fs::copy_file(fs::path(ks()) / "identities/learner/permissions.p7s", m / "permissions.p7s",
                  fs::copy_options::overwrite_existing);
    const std::string e = Error("borrowed");
    EXPECT_EQ(e.rfind((m / "permissions.p7s").string() + ": grants subject \"CN=learner\"", 0), 0u) << e;
  }
}

TEST_F(KeystoreTest, AnEditedGovernanceIsNamedAndNoParticipantStarts) {
  const std::string copy = (*tmp_) / "edited-governance";
  fs::remove_all(copy);
  fs::copy(ks(), copy, fs::copy_options::recursive);
  const fs::path g = fs::path(copy) / "public/governance.p7s";
  std::string text = Read(g);
  const size_t at = text.find("<allow_unauthenticated_participants>false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 41, "<allow_unauthenticated_participants>true ");
  Write(g, text);
  TransportConfig tc;
  tc.set_domain_id(200 + static_cast<uint32_t>(getpid() % 30));
  try {
    Participant p(tc, "keystore-test", {copy, "actor-0"});
    FAIL() << "a participant started with an edited governance";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(fs::absolute(g).string() + ": signature does not verify", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace qs
