/// @file security_material.cpp
/// The run's DDS Security material through OpenSSL 3's libcrypto (Debian's
/// libssl-dev). Every OpenSSL object is owned by a unique_ptr with its free
/// function; every return value is checked and turned into a SecurityError
/// carrying OpenSSL's own error text.
#include "resbed/security_material.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

namespace resbed {
namespace {

// ---------------------------------------------------------------- errors, RAII

/// OpenSSL's queued errors as one line (and the queue emptied).
std::string openssl_errors() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    text += (text.empty() ? "" : "; ") + std::string(buffer);
  }
  return text.empty() ? "no OpenSSL error queued" : text;
}

[[noreturn]] void fail(const std::string& what) { throw SecurityError("security: " + what + ": " + openssl_errors()); }

template <class T>
T* check(T* pointer, const std::string& what) {
  if (pointer == nullptr) fail(what);
  return pointer;
}
void check(int result, const std::string& what) {
  if (result <= 0) fail(what);
}

struct Free {
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Free>;
using Certificate = std::unique_ptr<X509, Free>;
using Bio = std::unique_ptr<BIO, Free>;

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  if (size < 0 || (size > 0 && data == nullptr)) fail("reading a memory BIO");
  return std::string(data, static_cast<std::size_t>(size));
}

// ---------------------------------------------------------------- files

/// Writes `text` to a new file `path` with `mode` (O_EXCL: never over an
/// existing file, so a key is never left readable by an earlier mode).
void write_new_file(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw SecurityError("security: cannot create " + path + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      throw SecurityError("security: cannot write " + path + ": " + std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  // umask may have narrowed the mode; a key must be exactly 0600.
  if (::fchmod(fd, mode) != 0 || ::close(fd) != 0)
    throw SecurityError("security: cannot finish " + path + ": " + std::strerror(errno));
}

void make_private_dir(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST)
    throw SecurityError("security: cannot create " + path + ": " + std::strerror(errno));
  if (::chmod(path.c_str(), 0700) != 0)
    throw SecurityError("security: cannot set the mode of " + path + ": " + std::strerror(errno));
}

// ---------------------------------------------------------------- keys, certificates

Key make_key() { return Key(check(EVP_EC_gen("P-256"), "generating a P-256 key")); }

std::string pem_of(const Certificate& certificate) {
  Bio bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_X509(bio.get(), certificate.get()), "PEM_write_bio_X509");
  return bio_text(bio.get());
}

std::string pem_of(const Key& key) {
  Bio bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_PrivateKey(bio.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr),
        "PEM_write_bio_PrivateKey");
  return bio_text(bio.get());
}

void add_extension(X509* certificate, X509* issuer, int nid, const char* value) {
  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, issuer, certificate, nullptr, nullptr, 0);
  std::unique_ptr<X509_EXTENSION, Free> extension(
      check(X509V3_EXT_conf_nid(nullptr, &context, nid, value), std::string("extension ") + value));
  check(X509_add_ext(certificate, extension.get(), -1), std::string("X509_add_ext ") + value);
}

/// The subject of a participant: CN=<name>, and where its GUID prefix must
/// lie in a given half (KeyHalf), CN=<name>.<k> with the first k that puts
/// it there (one or two tries on average). One RDN only: both vendors then
/// compare a permissions document's subject_name with the certificate
/// without any question of RDN order.
using Name = std::unique_ptr<X509_NAME, decltype(&X509_NAME_free)>;
Name participant_subject(const std::string& name, KeyHalf half) {
  for (int k = 0; k < 256; ++k) {
    Name subject(check(X509_NAME_new(), "X509_NAME_new"), &X509_NAME_free);
    const std::string common_name = k == 0 ? name : name + "." + std::to_string(k);
    check(X509_NAME_add_entry_by_txt(subject.get(), "CN", MBSTRING_UTF8,
                                     reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1, 0),
          "subject CN=" + common_name);
    if (half == KeyHalf::kAny) return subject;
    // What both vendors hash for the GUID prefix (Fast DDS: X509_NAME_digest).
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    check(X509_NAME_digest(subject.get(), EVP_sha256(), md, &length), "hashing the subject of " + name);
    const bool high = (md[0] & 0x80) != 0;
    if (high == (half == KeyHalf::kHigh)) return subject;
  }
  throw SecurityError("security: no subject for " + name + " puts its GUID in the asked half in 256 tries");
}

/// RFC 2253 text of a name (what Fast DDS compares permissions against).
std::string rfc2253(X509_NAME* name) {
  Bio bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253) >= 0 ? 1 : 0, "X509_NAME_print_ex");
  return bio_text(bio.get());
}

/// A certificate of `subject_key` named `subject`, signed by `issuer_key`
/// (and named after `issuer`; nullptr: self-signed).
Certificate make_certificate(X509_NAME* subject, EVP_PKEY* subject_key, X509* issuer, EVP_PKEY* issuer_key,
                             bool is_ca, long serial, const Validity& validity) {
  const std::string common_name = rfc2253(subject);
  Certificate certificate(check(X509_new(), "X509_new"));
  X509* c = certificate.get();
  check(X509_set_version(c, 2), "X509_set_version");
  check(ASN1_INTEGER_set(X509_get_serialNumber(c), serial), "serial number");
  check(ASN1_TIME_set(X509_getm_notBefore(c), std::chrono::system_clock::to_time_t(validity.not_before)) != nullptr,
        "notBefore");
  check(ASN1_TIME_set(X509_getm_notAfter(c), std::chrono::system_clock::to_time_t(validity.not_after)) != nullptr,
        "notAfter");
  check(X509_set_pubkey(c, subject_key), "X509_set_pubkey");
  check(X509_set_subject_name(c, subject), "X509_set_subject_name");
  X509_NAME* name = X509_get_subject_name(c);
  check(X509_set_issuer_name(c, issuer != nullptr ? X509_get_subject_name(issuer) : name), "X509_set_issuer_name");
  X509* signer = issuer != nullptr ? issuer : c;
  add_extension(c, signer, NID_basic_constraints, is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(c, signer, NID_key_usage, is_ca ? "critical,keyCertSign,cRLSign,digitalSignature"
                                                : "critical,digitalSignature,keyAgreement");
  add_extension(c, signer, NID_subject_key_identifier, "hash");
  check(X509_sign(c, issuer_key, EVP_sha256()), "signing the certificate of " + common_name);
  return certificate;
}

/// `document` S/MIME-signed (clear-signed, text/plain) by `signer`: what
/// `openssl smime -sign -text` writes.
std::string smime_sign(const std::string& document, X509* signer, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(check(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())), "BIO_new_mem_buf"));
  std::unique_ptr<PKCS7, Free> signature(check(PKCS7_sign(signer, key, nullptr, in.get(), flags), "PKCS7_sign"));
  Bio out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(SMIME_write_PKCS7(out.get(), signature.get(), in.get(), flags), "SMIME_write_PKCS7");
  return bio_text(out.get());
}

// ---------------------------------------------------------------- documents

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// xs:dateTime in UTC, seconds precision ("2026-12-24T07:00:00").
std::string xml_time(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  return buffer;
}

const char* protection_kind(SecurityMode mode) { return mode == SecurityMode::kEncrypt ? "ENCRYPT" : "SIGN"; }

/// The payload's own protection. Under `sign` the submessage MAC
/// (metadata_protection_kind SIGN) already covers the serialized payload, so
/// the payload gets no second MAC: Fast DDS 2.9.1 fails to decode payloads
/// of its own with data_protection_kind SIGN ("Error decoding encoded
/// payload", checked here on every Fast DDS run), while under ENCRYPT it works.
const char* data_protection_kind(SecurityMode mode) { return mode == SecurityMode::kEncrypt ? "ENCRYPT" : "NONE"; }

std::string topics_xml(const std::vector<std::string>& topics) {
  std::string xml = "<topics>";
  for (const std::string& topic : topics) xml += "<topic>" + xml_escape(topic) + "</topic>";
  return xml + "</topics>";
}

/// The CA, its key and the folder layout of one security directory.
struct Authority {
  Key key;
  Certificate certificate;
  long next_serial = 2;
};

Authority make_authority(const std::string& dir, const std::string& ca_name, const Validity& validity) {
  Authority ca{make_key(), nullptr};
  const Name subject = participant_subject(ca_name, KeyHalf::kAny);
  ca.certificate = make_certificate(subject.get(), ca.key.get(), nullptr, ca.key.get(), true, 1, validity);
  write_new_file(dir + "/identity_ca.pem", pem_of(ca.certificate), 0644);
  // The CA's key signs nothing after this run's start, but it is kept
  // beside the rest (0600) so that a researcher can issue more identities.
  write_new_file(dir + "/identity_ca_key.pem", pem_of(ca.key), 0600);
  return ca;
}

void write_identity(const std::string& dir, Authority& ca, const ParticipantGrant& grant, int domain_id,
                    const Validity& validity) {
  const std::string own = dir + "/" + grant.name;
  make_private_dir(own);
  Key key = make_key();
  const Name subject = participant_subject(grant.name, grant.key_half);
  const Certificate certificate =
      make_certificate(subject.get(), key.get(), ca.certificate.get(), ca.key.get(), false, ca.next_serial++, validity);
  write_new_file(own + "/cert.pem", pem_of(certificate), 0644);
  write_new_file(own + "/key.pem", pem_of(key), 0600);
  write_new_file(own + "/permissions.p7s",
                 smime_sign(permissions_xml(grant, rfc2253(subject.get()), domain_id, validity), ca.certificate.get(),
                            ca.key.get()),
                 0644);
}

void prepare_dir(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_empty(dir, ec))
    throw SecurityError("security: " + dir + " is not empty: its material would mix with the new run's");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw SecurityError("security: cannot create " + dir + ": " + ec.message());
  make_private_dir(dir);
}

// ---------------------------------------------------------------- verification

std::string read_file_text(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw SecurityError("security: cannot read " + path + ": " + openssl_errors());
  std::string text;
  char buffer[4096];
  int n = 0;
  while ((n = BIO_read(bio.get(), buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
  return text;
}

Certificate read_certificate(const std::string& path) {
  const std::string pem = read_file_text(path);
  Bio bio(check(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), "BIO_new_mem_buf"));
  X509* certificate = PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr);
  if (certificate == nullptr) throw SecurityError("security: " + path + ": not a PEM certificate: " + openssl_errors());
  return Certificate(certificate);
}

struct StoreFree {
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
};

/// A store trusting `ca`; certificates checked at `now`, or without any
/// time check for nullopt.
std::unique_ptr<X509_STORE, StoreFree> store_of(X509* ca, std::optional<std::chrono::system_clock::time_point> now) {
  std::unique_ptr<X509_STORE, StoreFree> store(check(X509_STORE_new(), "X509_STORE_new"));
  check(X509_STORE_add_cert(store.get(), ca), "X509_STORE_add_cert");
  X509_VERIFY_PARAM* param = X509_STORE_get0_param(store.get());
  if (now)
    X509_VERIFY_PARAM_set_time(param, std::chrono::system_clock::to_time_t(*now));
  else
    X509_VERIFY_PARAM_set_flags(param, X509_V_FLAG_NO_CHECK_TIME);
  return store;
}

/// The signed text of an S/MIME document whose signature verifies against `ca`.
std::string verified_document(const std::string& path, X509* ca, const std::string& ca_path) {
  const std::string smime = read_file_text(path);
  Bio in(check(BIO_new_mem_buf(smime.data(), static_cast<int>(smime.size())), "BIO_new_mem_buf"));
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Free> signature(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!signature) throw SecurityError("security: " + path + ": not an S/MIME signed document: " + openssl_errors());
  // The signature only: a document's own validity is its grant's
  // not_before/not_after (named there), the CA's is checked with the identity.
  auto store = store_of(ca, std::nullopt);
  Bio out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  if (PKCS7_verify(signature.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw SecurityError("security: " + path + ": its signature does not verify against " + ca_path +
                        " (changed after signing, or signed by another CA): " + openssl_errors());
  return bio_text(out.get());
}

std::string between(const std::string& text, const std::string& open, const std::string& close, std::size_t from = 0) {
  const std::size_t a = text.find(open, from);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(close, a + open.size());
  return b == std::string::npos ? "" : text.substr(a + open.size(), b - a - open.size());
}

/// xs:dateTime without a zone (as permissions_xml writes it) as UTC.
std::optional<std::chrono::system_clock::time_point> parse_xml_time(const std::string& text) {
  std::tm utc{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &utc);
  if (end == nullptr) return std::nullopt;
  return std::chrono::system_clock::from_time_t(timegm(&utc));
}

}  // namespace

void verify_security_files(const SecurityFiles& files, std::chrono::system_clock::time_point now) {
  const Certificate identity_ca = read_certificate(files.identity_ca);
  const Certificate certificate = read_certificate(files.identity_certificate);
  // The documents first: an expired run names its permissions' not_after.
  const Certificate permissions_ca = read_certificate(files.permissions_ca);
  (void)verified_document(files.governance, permissions_ca.get(), files.permissions_ca);
  const std::string permissions = verified_document(files.permissions, permissions_ca.get(), files.permissions_ca);
  const std::string subject = rfc2253(X509_get_subject_name(certificate.get()));
  const std::size_t grant = permissions.find("<subject_name>" + xml_escape(subject) + "</subject_name>");
  if (grant == std::string::npos)
    throw SecurityError("security: " + files.permissions + ": no grant for " + subject);
  const std::string not_before = between(permissions, "<not_before>", "</not_before>", grant);
  const std::string not_after = between(permissions, "<not_after>", "</not_after>", grant);
  const auto from = parse_xml_time(not_before), until = parse_xml_time(not_after);
  if (!from || !until)
    throw SecurityError("security: " + files.permissions + ": the grant for " + subject + " has no readable validity");
  if (now < *from)
    throw SecurityError("security: " + files.permissions + ": the grant for " + subject + " is not valid before " +
                        not_before);
  if (now > *until)
    throw SecurityError("security: " + files.permissions + ": the grant for " + subject + " expired at " + not_after +
                        " (not_after)");
  auto store = store_of(identity_ca.get(), now);
  std::unique_ptr<X509_STORE_CTX, StoreFree> context(check(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
  check(X509_STORE_CTX_init(context.get(), store.get(), certificate.get(), nullptr), "X509_STORE_CTX_init");
  if (X509_verify_cert(context.get()) != 1)
    throw SecurityError("security: " + files.identity_certificate + ": does not verify against " + files.identity_ca +
                        ": " + X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
}

Validity Validity::from_now(int days) {
  const auto now = std::chrono::system_clock::now();
  return {now - std::chrono::hours(1), now + std::chrono::hours(24) * days};
}

std::string governance_xml(int domain_id, SecurityMode mode) {
  if (mode == SecurityMode::kNone) throw SecurityError("security: a governance document needs sign or encrypt");
  const char* kind = protection_kind(mode);
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n"
      << "    <domain_rule>\n"
      << "      <domains><id>" << domain_id << "</id></domains>\n"
      << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>" << kind << "</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>" << kind << "</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n"
      << "        <topic_rule>\n"
      << "          <topic_expression>*</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << data_protection_kind(mode) << "</data_protection_kind>\n"
      << "        </topic_rule>\n"
      << "      </topic_access_rules>\n"
      << "    </domain_rule>\n"
      << "  </domain_access_rules>\n"
      << "</dds>\n";
  return xml.str();
}

std::string permissions_xml(const ParticipantGrant& grant, const std::string& subject, int domain_id,
                            const Validity& validity) {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n"
      << "    <grant name=\"" << xml_escape(grant.name) << "\">\n"
      << "      <subject_name>" << xml_escape(subject) << "</subject_name>\n"
      << "      <validity><not_before>" << xml_time(validity.not_before) << "</not_before><not_after>"
      << xml_time(validity.not_after) << "</not_after></validity>\n";
  if (!grant.publish.empty() || !grant.subscribe.empty()) {
    xml << "      <allow_rule>\n"
        << "        <domains><id>" << domain_id << "</id></domains>\n";
    if (!grant.publish.empty()) xml << "        <publish>" << topics_xml(grant.publish) << "</publish>\n";
    if (!grant.subscribe.empty()) xml << "        <subscribe>" << topics_xml(grant.subscribe) << "</subscribe>\n";
    xml << "      </allow_rule>\n";
  }
  xml << "      <default>DENY</default>\n"
      << "    </grant>\n"
      << "  </permissions>\n"
      << "</dds>\n";
  return xml.str();
}

void write_security_material(const std::string& dir, int domain_id, SecurityMode mode,
                             const std::vector<ParticipantGrant>& grants, const Validity& validity) {
  prepare_dir(dir);
  Authority ca = make_authority(dir, "resbed run CA", validity);
  write_new_file(dir + "/governance.p7s", smime_sign(governance_xml(domain_id, mode), ca.certificate.get(), ca.key.get()),
                 0644);
  for (const ParticipantGrant& grant : grants) write_identity(dir, ca, grant, domain_id, validity);
}

void write_foreign_identity(const std::string& dir, const std::string& ca_name, int domain_id, SecurityMode mode,
                            const ParticipantGrant& grant, const Validity& validity) {
  prepare_dir(dir);
  Authority ca = make_authority(dir, ca_name, validity);
  write_new_file(dir + "/governance.p7s", smime_sign(governance_xml(domain_id, mode), ca.certificate.get(), ca.key.get()),
                 0644);
  write_identity(dir, ca, grant, domain_id, validity);
}

// ---------------------------------------------------------------- security.hpp

std::string dds_security_log_path(const std::string& out_dir, const std::string& participant) {
  return out_dir + "/logs/" + participant + ".dds-security.log";
}

const char* security_mode_name(SecurityMode mode) {
  switch (mode) {
    case SecurityMode::kNone: return "none";
    case SecurityMode::kSign: return "sign";
    case SecurityMode::kEncrypt: return "encrypt";
  }
  return "none";
}

std::optional<SecurityMode> parse_security_mode(const std::string& name) {
  for (SecurityMode mode : {SecurityMode::kNone, SecurityMode::kSign, SecurityMode::kEncrypt})
    if (name == security_mode_name(mode)) return mode;
  return std::nullopt;
}

std::string security_dir(const std::string& out_dir) { return out_dir + "/security"; }

SecurityFiles security_files(const std::string& dir, const std::string& participant, SecurityMode mode) {
  SecurityFiles files;
  files.mode = mode;
  files.identity_ca = dir + "/identity_ca.pem";
  files.permissions_ca = dir + "/identity_ca.pem";
  files.governance = dir + "/governance.p7s";
  files.identity_certificate = dir + "/" + participant + "/cert.pem";
  files.private_key = dir + "/" + participant + "/key.pem";
  files.permissions = dir + "/" + participant + "/permissions.p7s";
  return files;
}

}  // namespace resbed
