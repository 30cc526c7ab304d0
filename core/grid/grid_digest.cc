#include "core/grid/grid_digest.h"

#include <openssl/evp.h>

#include <atomic>
#include <bit>

namespace relayplan {
namespace {

std::atomic<uint64_t> digests_computed{0};

void AppendUint32(std::string& out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

void AppendFloat64(std::string& out, double value) {
  const uint64_t bits = std::bit_cast<uint64_t>(value);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}

}  // namespace

std::string GridDigestOf(const GridDigestInput& input) {
  digests_computed.fetch_add(1, std::memory_order_relaxed);
  std::string header = "relayplan-grid-v1";
  AppendUint32(header, input.width);
  AppendUint32(header, input.height);
  AppendFloat64(header, input.resolution_m);
  AppendFloat64(header, input.origin_x);
  AppendFloat64(header, input.origin_y);
  AppendFloat64(header, input.origin_yaw);

  unsigned char hash[EVP_MAX_MD_SIZE];
  unsigned int hash_length = 0;
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  EVP_DigestInit_ex(context, EVP_sha256(), nullptr);
  EVP_DigestUpdate(context, header.data(), header.size());
  EVP_DigestUpdate(context, input.data.data(), input.data.size());
  EVP_DigestFinal_ex(context, hash, &hash_length);
  EVP_MD_CTX_free(context);

  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * hash_length);
  for (unsigned int i = 0; i < hash_length; ++i) {
    hex.push_back(kHex[hash[i] >> 4]);
    hex.push_back(kHex[hash[i] & 0xf]);
  }
  return hex;
}

uint64_t GridDigestsComputed() { return digests_computed.load(std::memory_order_relaxed); }

}  // namespace relayplan
