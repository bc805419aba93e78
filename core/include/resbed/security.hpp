/// @file security.hpp
/// DDS Security (OMG DDS Security 1.1) of a run: the mode a scenario asks
/// for (`security:` section, `--security none|sign|encrypt`), and the files
/// one participant's built-in plugins are configured from. Both vendors'
/// backends read the same files (docs/security.md):
///
///   <run>/security/identity_ca.pem        the run's CA (identity and permissions CA alike)
///   <run>/security/governance.p7s         the governance document, S/MIME-signed by the CA
///   <run>/security/<name>/cert.pem        the participant's identity certificate (CN=<name>)
///   <run>/security/<name>/key.pem         its private key (mode 0600)
///   <run>/security/<name>/permissions.p7s its permissions document, S/MIME-signed by the CA
///
/// security_material.hpp writes them; the transports only read them.
#pragma once

#include <optional>
#include <string>

#include "resbed/errors.hpp"

namespace resbed {

/// What a secured run protects: nothing (plain DDS), authentication +
/// access control + signed (GMAC) traffic, or the same with encrypted
/// (AES-GCM) traffic.
enum class SecurityMode { kNone, kSign, kEncrypt };

/// "none", "sign", "encrypt".
const char* security_mode_name(SecurityMode mode);
/// The mode of a name, or nullopt for anything else.
std::optional<SecurityMode> parse_security_mode(const std::string& name);

/// The scenario's `security:` section.
struct SecuritySpec {
  SecurityMode mode = SecurityMode::kNone;
  /// A secured `--transport mixed` run is refused (exit 2) unless this is
  /// set (`mixed_vendors: attempt`): its handshakes are made to avoid the
  /// DH+MODP bug, but Cyclone 0.10 still rejects a peer in about half of
  /// such runs (docs/security.md), so it is for experiments only.
  bool attempt_mixed_vendors = false;
  /// How many times the launcher starts a secured run's processes when
  /// their discovery ends because an authentication never completed
  /// (`authentication_attempts`, 1 to 10; kAuthenticationNeverCompleted in
  /// transport.hpp): Fast DDS 2.9.1 leaves a pair of participants
  /// unauthenticated in about 1 run in 3 to 1 in 6 (docs/security.md).
  /// Nothing is stepped before discovery ends, so a run started again gives
  /// the same traces; 1 turns it off (to see the stall itself).
  int authentication_attempts = kDefaultAuthenticationAttempts;
  static constexpr int kDefaultAuthenticationAttempts = 4;
  static constexpr int kMaxAuthenticationAttempts = 10;
};

/// Security material that cannot be made or used (OpenSSL failure, a file
/// that cannot be written, a document a plugin refuses). The message names
/// the file and the cause.
class SecurityError : public Error {
 public:
  using Error::Error;
};

/// The files of one participant (absolute or run-relative paths, as given).
struct SecurityFiles {
  SecurityMode mode = SecurityMode::kNone;
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
  /// The participant's DDS security log (empty: none): Fast DDS' logging
  /// plugin builtin.DDS_LogTopic writes it; Cyclone, which has no logging
  /// plugin, its trace of discovery and security events (docs/security.md).
  std::string log_file;
};

/// The run directory's security folder: <out_dir>/security.
std::string security_dir(const std::string& out_dir);

/// Where participant `participant` of the run in `out_dir` writes its DDS
/// security log (SecurityFiles::log_file): <out_dir>/logs/<participant>.dds-security.log.
std::string dds_security_log_path(const std::string& out_dir, const std::string& participant);

/// The files of participant `participant` ("plant", "agent-3", ...) in
/// `dir` (security_dir()), laid out as above.
SecurityFiles security_files(const std::string& dir, const std::string& participant, SecurityMode mode);

}  // namespace resbed
