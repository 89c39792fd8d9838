// SPDX-License-Identifier: Apache-2.0
#include "server/tls.h"

#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "grpcpp/security/server_credentials.h"
#include "server/options.h"

namespace evasion::server {
namespace {

absl::StatusOr<std::string> ReadPem(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, " cannot be read"));
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().find("-----BEGIN ") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, " is not a PEM file"));
  }
  return s.str();
}

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};

std::unique_ptr<BIO, BioFree> Bio(const std::string& pem) {
  return std::unique_ptr<BIO, BioFree>(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
}

// The certificate in `pem`, read from `path` for `flag`; else that flag's error.
absl::StatusOr<std::unique_ptr<X509, X509Free>> ParseCertificate(const char* flag,
                                                                 const std::string& path,
                                                                 const std::string& pem) {
  std::unique_ptr<X509, X509Free> x509(
      PEM_read_bio_X509(Bio(pem).get(), nullptr, nullptr, nullptr));
  if (!x509) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, " holds no PEM certificate"));
  }
  return x509;
}

}  // namespace

absl::StatusOr<std::shared_ptr<const TlsFiles>> LoadTlsFiles(const ServerOptions& options) {
  if (options.tls_cert.empty()) return std::shared_ptr<const TlsFiles>();
  auto files = std::make_shared<TlsFiles>();
  files->cert_path = options.tls_cert;
  files->key_path = options.tls_key;
  files->client_ca_path = options.tls_client_ca;
  absl::StatusOr<std::string> cert = ReadPem("--tls-cert", options.tls_cert);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem("--tls-key", options.tls_key);
  if (!key.ok()) return key.status();
  files->cert_pem = *std::move(cert);
  files->key_pem = *std::move(key);

  absl::StatusOr<std::unique_ptr<X509, X509Free>> x509 =
      ParseCertificate("--tls-cert", options.tls_cert, files->cert_pem);
  if (!x509.ok()) return x509.status();
  std::unique_ptr<EVP_PKEY, KeyFree> pkey(
      PEM_read_bio_PrivateKey(Bio(files->key_pem).get(), nullptr, nullptr, nullptr));
  if (!pkey) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key ", options.tls_key, " holds no unencrypted PEM private key"));
  }
  if (X509_check_private_key(x509->get(), pkey.get()) != 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--tls-key ", options.tls_key, " does not match --tls-cert ", options.tls_cert));
  }
  if (!options.tls_client_ca.empty()) {
    absl::StatusOr<std::string> ca = ReadPem("--tls-client-ca", options.tls_client_ca);
    if (!ca.ok()) return ca.status();
    files->client_ca_pem = *std::move(ca);
    EVASION_RETURN_IF_ERROR(
        ParseCertificate("--tls-client-ca", options.tls_client_ca, files->client_ca_pem).status());
  }
  return std::shared_ptr<const TlsFiles>(std::move(files));
}

std::shared_ptr<grpc::ServerCredentials> GrpcServerCredentials(const TlsFiles* files) {
  if (files == nullptr) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl(
      files->mutual() ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
                      : GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  ssl.pem_root_certs = files->client_ca_pem;
  ssl.pem_key_cert_pairs.push_back({files->key_pem, files->cert_pem});
  return grpc::SslServerCredentials(ssl);
}

}  // namespace evasion::server
