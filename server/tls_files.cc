#include "server/tls_files.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

namespace relayplan::server {
namespace {

struct BioFree {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
struct X509Free {
  void operator()(X509* cert) const { X509_free(cert); }
};
struct KeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Certificate = std::unique_ptr<X509, X509Free>;
using PrivateKey = std::unique_ptr<EVP_PKEY, KeyFree>;

Bio MemoryBio(std::string_view pem) { return Bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size()))); }

// OpenSSL's reason for the last failure, and clears its queue.
std::string OpenSslReason() {
  const unsigned long error = ERR_peek_last_error();
  ERR_clear_error();
  if (error == 0) return "no PEM block found";
  const char* reason = ERR_reason_error_string(error);
  return reason != nullptr ? reason : "unreadable PEM";
}

// Passphrase callback that refuses: an encrypted key cannot be served.
int NoPassphrase(char*, int, int, void*) { return -1; }

}  // namespace

absl::Status CheckTlsKeyPair(std::string_view cert_chain_pem, std::string_view private_key_pem) {
  ERR_clear_error();
  Bio cert_bio = MemoryBio(cert_chain_pem);
  const Certificate cert(cert_bio ? PEM_read_bio_X509(cert_bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (cert == nullptr) {
    return absl::InvalidArgumentError("--tls_cert holds no PEM certificate (" + OpenSslReason() + ")");
  }
  Bio key_bio = MemoryBio(private_key_pem);
  const PrivateKey key(key_bio ? PEM_read_bio_PrivateKey(key_bio.get(), nullptr, NoPassphrase, nullptr) : nullptr);
  if (key == nullptr) {
    return absl::InvalidArgumentError("--tls_key holds no unencrypted PEM private key (" + OpenSslReason() + ")");
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    return absl::InvalidArgumentError(
        "--tls_key does not match --tls_cert: the private key is not the one of the certificate's public key");
  }
  return absl::OkStatus();
}

absl::Status CheckTlsClientCa(std::string_view ca_pem) {
  ERR_clear_error();
  Bio bio = MemoryBio(ca_pem);
  int count = 0;
  while (bio) {
    const Certificate cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
    if (cert == nullptr) break;
    ++count;
  }
  const unsigned long error = ERR_peek_last_error();
  // The loop ends with "no start line" once the bundle is exhausted.
  const bool exhausted = error == 0 || ERR_GET_REASON(error) == PEM_R_NO_START_LINE;
  if (count == 0 || !exhausted) {
    const std::string reason = count == 0 && exhausted ? "no PEM block found" : OpenSslReason();
    ERR_clear_error();
    return absl::InvalidArgumentError(count == 0 ? "--tls_client_ca holds no PEM certificate (" + reason + ")"
                                                 : "--tls_client_ca: certificate " + std::to_string(count + 1) +
                                                       " cannot be parsed (" + reason + ")");
  }
  ERR_clear_error();
  return absl::OkStatus();
}

}  // namespace relayplan::server
