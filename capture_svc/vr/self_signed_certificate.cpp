// The self-signed HTTPS certificate: see self_signed_certificate.hpp.
#include "capture_svc/vr/self_signed_certificate.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace egomi::capture {
namespace {

struct PkeyFree { void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); } };
struct X509Free { void operator()(X509* p) const { X509_free(p); } };
struct BioFree { void operator()(BIO* p) const { BIO_free_all(p); } };
struct ExtFree { void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); } };
using Pkey = std::unique_ptr<EVP_PKEY, PkeyFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Bio = std::unique_ptr<BIO, BioFree>;
using Ext = std::unique_ptr<X509_EXTENSION, ExtFree>;

constexpr long kValidity_s = 825L * 24 * 3600;

std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  std::array<char, 256> buf{};
  ERR_error_string_n(e, buf.data(), buf.size());
  return buf.data();
}

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("vr certificate: " + what + ": " + openssl_reason());
}

Bio read_bio(const std::filesystem::path& file) {
  return Bio(BIO_new_file(file.c_str(), "r"));
}

Cert load_cert(const std::filesystem::path& file) {
  const Bio bio = read_bio(file);
  if (!bio) return nullptr;
  return Cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

Pkey load_key(const std::filesystem::path& file) {
  const Bio bio = read_bio(file);
  if (!bio) return nullptr;
  return Pkey(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
}

void add_extension(X509* cert, int nid, const std::string& value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, cert, cert, nullptr, nullptr, 0);
  const Ext ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value.c_str()));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) fail("extension '" + value + "'");
}

// Writes `pem` to `file` through a temporary name with the given mode, then renames.
void write_atomically(const std::filesystem::path& file, const std::string& pem, mode_t mode) {
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw std::runtime_error("vr certificate: open " + tmp.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < pem.size()) {
    const ssize_t n = ::write(fd, pem.data() + done, pem.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("vr certificate: write " + tmp.string() + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("vr certificate: sync " + tmp.string() + ": " + std::strerror(err));
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("vr certificate: rename to " + file.string() + ": " + std::strerror(err));
  }
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_ctrl(bio, BIO_CTRL_INFO, 0, static_cast<void*>(&data));  // BIO_get_mem_data
  return std::string(data, static_cast<std::size_t>(std::max(n, 0L)));
}

std::string fingerprint(X509* cert) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  if (X509_digest(cert, EVP_sha256(), md.data(), &n) != 1) fail("digest");
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    std::array<char, 4> hex{};
    std::snprintf(hex.data(), hex.size(), i == 0 ? "%02X" : ":%02X", md[i]);
    out += hex.data();
  }
  return out;
}

void create_pair(const std::filesystem::path& cert_file, const std::filesystem::path& key_file,
                 const SelfSignedCertificate::Names& names) {
  const Pkey key(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!key) fail("EC P-256 key generation");
  const Cert cert(X509_new());
  if (!cert) fail("X509_new");
  X509_set_version(cert.get(), 2);  // v3
  std::array<unsigned char, 16> serial{};
  if (RAND_bytes(serial.data(), serial.size()) != 1) fail("serial number");
  serial[0] &= 0x7F;  // positive
  BIGNUM* bn = BN_bin2bn(serial.data(), static_cast<int>(serial.size()), nullptr);
  if (bn == nullptr || BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get())) == nullptr) {
    BN_free(bn);
    fail("serial number");
  }
  BN_free(bn);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);  // tolerate a headset clock behind
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), kValidity_s);
  X509_set_pubkey(cert.get(), key.get());
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("EgoMI"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("egomi-vr"), -1, -1, 0);
  X509_set_issuer_name(cert.get(), name);
  std::string san;
  for (const auto& d : names.dns) san += (san.empty() ? "DNS:" : ",DNS:") + d;
  for (const auto& ip : names.ip) san += (san.empty() ? "IP:" : ",IP:") + ip;
  if (!san.empty()) add_extension(cert.get(), NID_subject_alt_name, san);
  add_extension(cert.get(), NID_basic_constraints, "critical,CA:FALSE");
  add_extension(cert.get(), NID_key_usage, "critical,digitalSignature");
  add_extension(cert.get(), NID_ext_key_usage, "serverAuth");
  add_extension(cert.get(), NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), key.get(), EVP_sha256()) == 0) fail("signing");

  const Bio key_bio(BIO_new(BIO_s_mem()));
  const Bio cert_bio(BIO_new(BIO_s_mem()));
  if (!key_bio || !cert_bio) fail("BIO_new");
  if (PEM_write_bio_PrivateKey(key_bio.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1) fail("key PEM");
  if (PEM_write_bio_X509(cert_bio.get(), cert.get()) != 1) fail("certificate PEM");
  // The key first: a certificate without its key would be reused in vain.
  write_atomically(key_file, bio_text(key_bio.get()), 0600);
  write_atomically(cert_file, bio_text(cert_bio.get()), 0644);
}

}  // namespace

SelfSignedCertificate SelfSignedCertificate::load_or_create(const std::filesystem::path& dir, const Names& names) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("vr certificate: create " + dir.string() + ": " + ec.message());
  ::chmod(dir.c_str(), 0700);
  SelfSignedCertificate self;
  self.cert_file_ = dir / "cert.pem";
  self.key_file_ = dir / "key.pem";
  Cert cert = load_cert(self.cert_file_);
  Pkey key = load_key(self.key_file_);
  ERR_clear_error();
  if (!cert || !key || X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    create_pair(self.cert_file_, self.key_file_, names);
    self.created_ = true;
    cert = load_cert(self.cert_file_);
    if (!cert) fail("reading back " + self.cert_file_.string());
  }
  self.sha256_ = fingerprint(cert.get());
  return self;
}

SelfSignedCertificate::Names SelfSignedCertificate::host_names() {
  Names n;
  n.dns = {"localhost"};
  n.ip = {"127.0.0.1", "::1"};
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) == 0 && host[0] != '\0' &&
      std::string_view(host.data()) != "localhost") {
    n.dns.emplace_back(host.data());
  }
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return n;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || (a->ifa_flags & IFF_UP) == 0 || (a->ifa_flags & IFF_LOOPBACK) != 0) continue;
    std::array<char, INET6_ADDRSTRLEN> text{};
    if (a->ifa_addr->sa_family == AF_INET) {
      const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
      ::inet_ntop(AF_INET, &in->sin_addr, text.data(), text.size());
    } else if (a->ifa_addr->sa_family == AF_INET6) {
      const auto* in6 = reinterpret_cast<const sockaddr_in6*>(a->ifa_addr);
      const uint8_t* b = in6->sin6_addr.s6_addr;
      if (b[0] == 0xfe && (b[1] & 0xc0) == 0x80) continue;  // fe80::/10, link-local
      ::inet_ntop(AF_INET6, &in6->sin6_addr, text.data(), text.size());
    } else {
      continue;
    }
    if (std::find(n.ip.begin(), n.ip.end(), text.data()) == n.ip.end()) n.ip.emplace_back(text.data());
  }
  ::freeifaddrs(list);
  return n;
}

}  // namespace egomi::capture
