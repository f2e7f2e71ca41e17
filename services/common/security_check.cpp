#include "security_check.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "dds_node.hpp"

namespace uavplan::dds {

namespace {

using Properties = eprosima::fastrtps::rtps::PropertyPolicy;

const std::string kAuth = "dds.sec.auth.builtin.PKI-DH.";
const std::string kAccess = "dds.sec.access.builtin.Access-Permissions.";

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::optional<std::string> property(const Properties& properties, const std::string& name) {
  for (const auto& p : properties.properties())
    if (p.name() == name) return p.value();
  return std::nullopt;
}

// The path of a file:// property, which must exist.
std::string file_of(const Properties& properties, const std::string& name) {
  const auto uri = property(properties, name);
  if (!uri) throw DdsConfigError("DDS Security: the profile sets no " + name);
  if (uri->rfind("file://", 0) != 0) throw DdsConfigError("DDS Security: " + name + " is not a file:// URI: " + *uri);
  const std::string path = uri->substr(7);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw DdsConfigError("DDS Security: " + path + " (" + name + ") does not exist or is not a file");
  if (!std::ifstream(path)) throw DdsConfigError("DDS Security: " + path + " (" + name + ") cannot be read");
  return path;
}

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown error";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

X509Ptr read_certificate(const std::string& path, const std::string& what) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  X509Ptr cert(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) throw DdsConfigError("DDS Security: " + path + " (" + what + ") is not a PEM certificate");
  return cert;
}

std::string subject_rfc2253(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

StorePtr store_of(X509* ca) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

void verify_chain(X509* cert, X509* ca, const std::string& cert_path, const std::string& ca_path) {
  const StorePtr store = store_of(ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1)
    throw DdsConfigError("DDS Security: identity certificate " + cert_path + ": " +
                         X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + " (identity CA " +
                         ca_path + ")");
}

void check_private_key(X509* cert, const std::string& key_path, const std::string& cert_path) {
  BioPtr in(BIO_new_file(key_path.c_str(), "r"));
  KeyPtr key(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) throw DdsConfigError("DDS Security: " + key_path + " is not an unencrypted PEM private key");
  if (X509_check_private_key(cert, key.get()) != 1)
    throw DdsConfigError("DDS Security: private key " + key_path + " is not the key of " + cert_path);
}

// An S/MIME document signed by `ca`; returns its content.
std::string verified_smime(const std::string& path, X509* ca, const std::string& ca_path) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  BIO* content = nullptr;
  Pkcs7Ptr p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  BioPtr content_owner(content);
  if (!p7) throw DdsConfigError("DDS Security: " + path + " is not an S/MIME signed document: " + openssl_error());
  const StorePtr store = store_of(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw DdsConfigError("DDS Security: " + path + " is not signed by the permissions CA " + ca_path + ": " +
                         openssl_error());
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// "2026-12-21T05:00:00" (the permissions' UTC dates) as seconds since the
// epoch; nullopt when it is not such a date.
std::optional<std::time_t> utc_seconds(const std::string& text) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return timegm(&tm);
}

// The text of the first <tag>...</tag> inside `xml`, trimmed.
std::string element(const std::string& xml, const std::string& tag) {
  const auto open = xml.find("<" + tag + ">");
  if (open == std::string::npos) return {};
  const auto from = open + tag.size() + 2, to = xml.find("</" + tag + ">", from);
  if (to == std::string::npos) return {};
  const auto first = xml.find_first_not_of(" \t\r\n", from), last = xml.find_last_not_of(" \t\r\n", to - 1);
  return first == std::string::npos || first > last ? std::string() : xml.substr(first, last - first + 1);
}

// The grant for `subject` exists and is valid now: Fast DDS refuses an
// expired or not-yet-valid grant silently (issue 19).
void check_grant(const std::string& permissions, const std::string& subject, const std::string& path) {
  std::string found;
  for (std::size_t at = permissions.find("<grant"); at != std::string::npos; at = permissions.find("<grant", at + 1)) {
    const auto end = permissions.find("</grant>", at);
    if (end == std::string::npos) break;
    const std::string grant = permissions.substr(at, end - at);
    const std::string named = element(grant, "subject_name");
    if (named != subject) {
      found += (found.empty() ? "" : ", ") + named;
      continue;
    }
    const std::string from = element(grant, "not_before"), until = element(grant, "not_after");
    const auto lo = utc_seconds(from), hi = utc_seconds(until);
    if (!lo || !hi)
      throw DdsConfigError("DDS Security: permissions " + path + ": the grant to '" + subject +
                           "' has no valid <validity> dates (not_before '" + from + "', not_after '" + until + "')");
    const std::time_t now = std::time(nullptr);
    if (now < *lo || now > *hi)
      throw DdsConfigError("DDS Security: permissions " + path + ": the grant to '" + subject + "' is valid from " +
                           from + " to " + until + " (UTC), not now: " + (now < *lo ? "not yet" : "expired") +
                           "; sign a new one (deploy/security/make-security)");
    return;
  }
  throw DdsConfigError("DDS Security: permissions " + path + " grant nothing to '" + subject +
                       "', the identity certificate's subject (they name: " + (found.empty() ? "nobody" : found) + ")");
}

}  // namespace

bool has_security(const Properties& properties) { return property(properties, "dds.sec.auth.plugin").has_value(); }

void check_security_files(const Properties& properties) {
  if (!has_security(properties)) return;
  const std::string ca_path = file_of(properties, kAuth + "identity_ca");
  const std::string cert_path = file_of(properties, kAuth + "identity_certificate");
  const std::string key_path = file_of(properties, kAuth + "private_key");
  const X509Ptr ca = read_certificate(ca_path, "identity CA");
  const X509Ptr cert = read_certificate(cert_path, "identity certificate");
  verify_chain(cert.get(), ca.get(), cert_path, ca_path);
  check_private_key(cert.get(), key_path, cert_path);
  if (!property(properties, "dds.sec.access.plugin")) return;
  const std::string pca_path = file_of(properties, kAccess + "permissions_ca");
  const X509Ptr pca = read_certificate(pca_path, "permissions CA");
  verified_smime(file_of(properties, kAccess + "governance"), pca.get(), pca_path);
  const std::string permissions_path = file_of(properties, kAccess + "permissions");
  check_grant(verified_smime(permissions_path, pca.get(), pca_path), subject_rfc2253(cert.get()), permissions_path);
}

}  // namespace uavplan::dds
