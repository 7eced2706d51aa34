// Sha256: the SHA-256 digest (FIPS 180-4), to name datasets by content ("sha256:<hex>") so a
// model file records exactly which data trained it. Python's hashlib.sha256 gives the same.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace edwa {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t bytes);
  // Lower-case hex of the digest; the object must not be updated afterwards.
  std::string hexDigest();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

std::string sha256Hex(const void* data, std::size_t bytes);

}  // namespace edwa
