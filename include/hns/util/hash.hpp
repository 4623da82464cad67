#pragma once
// FNV-1a, 64 bit: a stable digest of bytes (ids, files), never a secret.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace hns {

inline constexpr uint64_t kFnv1aBasis = 1469598103934665603ull;

// Continues `hash` over `bytes` (start from kFnv1aBasis).
inline uint64_t fnv1a(const void* bytes, size_t n, uint64_t hash = kFnv1aBasis) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  for (size_t i = 0; i < n; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  return hash;
}
inline uint64_t fnv1a(std::string_view s) { return fnv1a(s.data(), s.size()); }

}  // namespace hns
