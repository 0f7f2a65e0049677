// The self-signed certificate: made on first use with the requested names (read back with
// OpenSSL), the key private (0600), reused on the second call (same fingerprint), and
// replaced when the pair is broken.
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "capture_svc/vr/self_signed_certificate.hpp"

namespace egomi::capture {
namespace {

class SelfSignedCertificateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("egomi-vr-cert-" + std::to_string(getpid())) / "state/vr";
  }
  void TearDown() override { std::filesystem::remove_all(dir_.parent_path().parent_path()); }
  std::filesystem::path dir_;
};

TEST_F(SelfSignedCertificateTest, MadeOnceThenReused) {
  SelfSignedCertificate::Names names;
  names.dns = {"localhost", "egomi-host"};
  names.ip = {"127.0.0.1", "192.168.1.20"};
  const auto first = SelfSignedCertificate::load_or_create(dir_, names);
  EXPECT_TRUE(first.created());
  EXPECT_EQ(first.sha256().size(), 32U * 3 - 1);
  struct stat st {};
  ASSERT_EQ(::stat(first.key_file().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U);
  ASSERT_EQ(::stat(dir_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700U);

  FILE* f = std::fopen(first.cert_file().c_str(), "r");
  ASSERT_NE(f, nullptr);
  X509* cert = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  ASSERT_NE(cert, nullptr);
  EXPECT_EQ(X509_check_host(cert, "localhost", 0, 0, nullptr), 1);
  EXPECT_EQ(X509_check_host(cert, "egomi-host", 0, 0, nullptr), 1);
  EXPECT_EQ(X509_check_ip_asc(cert, "192.168.1.20", 0), 1);
  EXPECT_EQ(X509_check_ip_asc(cert, "10.0.0.1", 0), 0);
  EXPECT_EQ(X509_check_purpose(cert, X509_PURPOSE_SSL_SERVER, 0), 1);
  X509_free(cert);

  const auto second = SelfSignedCertificate::load_or_create(dir_, names);
  EXPECT_FALSE(second.created());
  EXPECT_EQ(second.sha256(), first.sha256());
  std::size_t leftovers = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) leftovers += e.path().extension() != ".pem";
  EXPECT_EQ(leftovers, 0U) << "temporary files left behind";
}

TEST_F(SelfSignedCertificateTest, ABrokenPairIsReplaced) {
  const auto first = SelfSignedCertificate::load_or_create(dir_, SelfSignedCertificate::host_names());
  std::ofstream(first.key_file(), std::ios::trunc) << "not a key";
  const auto second = SelfSignedCertificate::load_or_create(dir_, SelfSignedCertificate::host_names());
  EXPECT_TRUE(second.created());
  EXPECT_NE(second.sha256(), first.sha256());
  const auto third = SelfSignedCertificate::load_or_create(dir_, SelfSignedCertificate::host_names());
  EXPECT_FALSE(third.created());
}

TEST(SelfSignedCertificateNames, IncludeLoopback) {
  const auto names = SelfSignedCertificate::host_names();
  EXPECT_EQ(names.dns.front(), "localhost");
  EXPECT_NE(std::find(names.ip.begin(), names.ip.end(), "127.0.0.1"), names.ip.end());
}

}  // namespace
}  // namespace egomi::capture
