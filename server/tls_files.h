// Checks of the PEM files behind --tls_cert, --tls_key and --tls_client_ca,
// so that a wrong file is reported as what it is instead of gRPC's bare
// "cannot listen" (issue 15, fault 8).
//
// Status codes: InvalidArgument naming the flag and the reason (no PEM
// certificate, no PEM private key, a key that does not belong to the
// certificate, a certificate that cannot be parsed).
// Thread safety: pure functions (OpenSSL 3 needs no global set-up).
#ifndef RELAYPLAN_SERVER_TLS_FILES_H_
#define RELAYPLAN_SERVER_TLS_FILES_H_

#include <string_view>

#include "absl/status/status.h"

namespace relayplan::server {

// `cert_chain_pem` must hold at least one certificate (the first is the
// server's), `private_key_pem` an unencrypted private key whose public half
// is that certificate's.
[[nodiscard]] absl::Status CheckTlsKeyPair(std::string_view cert_chain_pem, std::string_view private_key_pem);

// `ca_pem` (the --tls_client_ca bundle) must hold at least one certificate,
// each one parseable.
[[nodiscard]] absl::Status CheckTlsClientCa(std::string_view ca_pem);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_TLS_FILES_H_
