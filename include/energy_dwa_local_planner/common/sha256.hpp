// Sha256: the SHA-256 digest, to name datasets by content ("sha256:<hex>") so a model file records
// exactly which data trained it. Computed by OpenSSL's EVP interface (libcrypto); Python's
// hashlib.sha256 gives the same.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace edwa {

class Sha256 {
 public:
  Sha256();  // throws std::runtime_error when OpenSSL cannot set up the digest
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t bytes);
  // Lower-case hex of the digest; the object must not be updated afterwards.
  std::string hexDigest();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

std::string sha256Hex(const void* data, std::size_t bytes);

}  // namespace edwa
