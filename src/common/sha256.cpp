#include "energy_dwa_local_planner/common/sha256.hpp"

#include <openssl/evp.h>

#include <stdexcept>

namespace edwa {

struct Sha256::Context {
  EVP_MD_CTX* md = nullptr;
  bool finished = false;
};

Sha256::Sha256() : ctx_(new Context) {
  ctx_->md = EVP_MD_CTX_new();
  if (ctx_->md == nullptr || EVP_DigestInit_ex(ctx_->md, EVP_sha256(), nullptr) != 1) {
    EVP_MD_CTX_free(ctx_->md);
    throw std::runtime_error("SHA-256: OpenSSL could not initialise the digest");
  }
}

Sha256::~Sha256() { EVP_MD_CTX_free(ctx_->md); }

void Sha256::update(const void* data, std::size_t bytes) {
  if (ctx_->finished) throw std::logic_error("SHA-256: update() after hexDigest()");
  if (bytes > 0 && EVP_DigestUpdate(ctx_->md, data, bytes) != 1)
    throw std::runtime_error("SHA-256: OpenSSL failed to hash " + std::to_string(bytes) + " bytes");
}

std::string Sha256::hexDigest() {
  if (ctx_->finished) throw std::logic_error("SHA-256: hexDigest() called twice");
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(ctx_->md, digest, &length) != 1)
    throw std::runtime_error("SHA-256: OpenSSL failed to finish the digest");
  ctx_->finished = true;
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 0xf]);
  }
  return out;
}

std::string sha256Hex(const void* data, std::size_t bytes) {
  Sha256 h;
  h.update(data, bytes);
  return h.hexDigest();
}

}  // namespace edwa
