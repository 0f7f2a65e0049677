// The HTTPS server's certificate: a self-signed one made with OpenSSL on first run and
// reused afterwards, so the headset's browser only asks the operator to accept it once.
//
// Files in `dir` (created 0700): cert.pem (X.509 v3, EC P-256, CN "egomi-vr", subjectAltName
// = the given DNS names and IP addresses, serverAuth, 825 days) and key.pem (PKCS#8, 0600).
// They are written to temporary names and renamed, so an interrupted run leaves no half
// pair. An existing pair is reused when both files load and the key matches the
// certificate; otherwise (missing, unreadable, mismatched) a new pair replaces it.
//
// Threading: call from one thread at start-up. Throws std::runtime_error naming the file
// and the OpenSSL or errno reason.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace egomi::capture {

class SelfSignedCertificate {
 public:
  struct Names {
    std::vector<std::string> dns;   // e.g. "localhost", the host name
    std::vector<std::string> ip;    // e.g. "127.0.0.1", the host's LAN addresses
  };

  /// Loads the pair in `dir`, or makes and stores a new one for `names`.
  static SelfSignedCertificate load_or_create(const std::filesystem::path& dir, const Names& names);

  /// localhost, 127.0.0.1, ::1, the host name and every IPv4/IPv6 address of an interface
  /// that is up (getifaddrs); link-local IPv6 left out.
  static Names host_names();

  const std::filesystem::path& cert_file() const { return cert_file_; }
  const std::filesystem::path& key_file() const { return key_file_; }
  bool created() const { return created_; }         // true: made by this call
  const std::string& sha256() const { return sha256_; }  // "AB:CD:..." of the DER certificate

 private:
  std::filesystem::path cert_file_;
  std::filesystem::path key_file_;
  bool created_ = false;
  std::string sha256_;
};

}  // namespace egomi::capture
