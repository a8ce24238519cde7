// DDS Security for one participant: a keystore made by qs-keys (deploy/apps/keys/qs-keys) and the identity
// in it that this process runs as (docs/reliability.md, "Security").
//
//   SecurityConfig sec{"runs/r1/keystore", "actor-3"};
//   Participant participant(cfg, "qs-actor-3", sec);   // participant.h: secured, or it throws
//
// Cyclone's built-in plugins refuse bad files with one generic code at participant creation
// (dds_create_participant: Error (-1)), so CheckKeystore checks the files first and names the one
// at fault: a missing keystore, identity or file; a certificate from another CA, expired or not
// yet valid; a private key that is not the certificate's; governance or permissions that are not
// signed, were edited after signing, or were signed by another permissions CA; permissions granted
// to another subject. A process asked to be secure never falls back to running unsecured: every
// failure throws.
#pragma once

#include <string>

namespace qs {

struct SecurityConfig {
  std::string keystore;  // a qs-keys keystore folder; "" = unsecured
  std::string identity;  // a folder under <keystore>/identities/
  bool enabled() const { return !keystore.empty(); }
};

// The files of one identity, as Cyclone takes them (absolute paths).
struct KeystoreFiles {
  std::string identity_ca, permissions_ca, governance;  // <keystore>/public/
  std::string certificate, private_key, permissions;    // <keystore>/identities/<identity>/
};

// The paths of sec's files, without reading them.
KeystoreFiles KeystorePaths(const SecurityConfig& sec);

// Checks every file of sec's identity as described above; ConfigError "<file>: <what is wrong>"
// (one line) otherwise. Returns the files.
KeystoreFiles CheckKeystore(const SecurityConfig& sec);

// The folder of Cyclone's built-in security plugins (libdds_security_{auth,ac,crypto}.so);
// ConfigError naming the missing library.
std::string SecurityPluginDir();

}  // namespace qs
