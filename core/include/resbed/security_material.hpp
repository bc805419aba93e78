/// @file security_material.hpp
/// Writes a run's DDS Security material with OpenSSL (libcrypto): a CA, a
/// P-256 identity certificate and key per participant, the governance
/// document and a permissions document per participant, both S/MIME-signed
/// by the CA (what `openssl smime -sign -text` writes, and what both
/// vendors' Access-Permissions plugins verify). Layout: security.hpp.
///
/// The documents follow the DDS Security 1.1 schemas
/// (omg_shared_ca_governance.xsd, omg_shared_ca_permissions.xsd), elements in
/// schema order.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "resbed/security.hpp"

namespace resbed {

/// Where a participant's GUID prefix must lie. Under DDS Security the first
/// 47 bits of a participant's GUID prefix are the SHA-256 of its
/// certificate's subject (DDS Security 1.1, 9.3.3; both vendors), and of
/// two participants the one with the lower GUID begins the handshake and
/// chooses its key agreement. Fast DDS 2.9.1 always begins with DH+MODP,
/// which Cyclone 0.10 cannot parse; Cyclone begins with ECDH, which Fast DDS
/// answers. A mixed run therefore gives every Cyclone participant a low
/// prefix (hash bit 0 clear) and every Fast DDS participant a high one, so
/// every cross-vendor handshake is Cyclone's, with ECDH (docs/security.md).
enum class KeyHalf { kAny, kLow, kHigh };

/// What one participant may publish and subscribe (DDS topic names).
struct ParticipantGrant {
  std::string name;  ///< participant name, also the certificate's CN
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  KeyHalf key_half = KeyHalf::kAny;
};

/// The validity window of the certificates and of every grant.
struct Validity {
  std::chrono::system_clock::time_point not_before;
  std::chrono::system_clock::time_point not_after;
  /// From an hour ago (clock skew between processes) to `days` from now.
  static Validity from_now(int days);
};

/// The governance document of a run on `domain_id` in `mode` (not kNone):
/// unauthenticated participants refused, join access control on, RTPS,
/// discovery, liveliness, metadata and data protection SIGN (kSign) or
/// ENCRYPT (kEncrypt), read and write access control on every topic.
std::string governance_xml(int domain_id, SecurityMode mode);

/// The permissions document of one participant: exactly its grant's topics
/// on `domain_id`, default DENY, for the certificate subject `subject`
/// (RFC 2253 form), valid over `validity`.
std::string permissions_xml(const ParticipantGrant& grant, const std::string& subject, int domain_id,
                            const Validity& validity);

/// Creates `dir` (must not exist or be empty) with the CA, the governance
/// document and every participant's certificate, key and permissions
/// (layout: security.hpp). Keys are written with mode 0600, the folders
/// 0700. Throws SecurityError naming the file on any failure.
void write_security_material(const std::string& dir, int domain_id, SecurityMode mode,
                             const std::vector<ParticipantGrant>& grants, const Validity& validity);

/// Checks one participant's files before its plugins load them, so that a
/// bad file is refused with a named error instead of a vendor's handshake
/// failure: the identity certificate verifies against the identity CA and
/// is valid at `now`; the governance and the permissions documents'
/// S/MIME signatures verify against the permissions CA (a document changed
/// after signing, or signed by another CA, fails); the permissions' grant
/// for the certificate's subject is valid at `now` (not_before, not_after).
/// Throws SecurityError naming the file and the reason.
void verify_security_files(const SecurityFiles& files, std::chrono::system_clock::time_point now);

/// A self-signed CA of its own (CN=<ca_name>) in `dir` and one identity of
/// `participant` it signed (the files of security_files(dir, participant)),
/// for an outsider whose identity no run trusts; its governance and
/// permissions are signed by that foreign CA. Throws SecurityError.
void write_foreign_identity(const std::string& dir, const std::string& ca_name, int domain_id, SecurityMode mode,
                            const ParticipantGrant& grant, const Validity& validity);

}  // namespace resbed
