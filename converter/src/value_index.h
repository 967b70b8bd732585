// Equal float tuples share one index: how a reader of per-primitive or per-corner data (glTF, PLY)
// turns copies into the shared positions, UVs and normals of OBJ's statements, so that the mesh builder
// welds them as for OBJ and smooth normals run across UV seams.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace texmesh {

// Bit-equal values (with -0 and +0 one) get the same index; the scan's vertex count, not its copies'.
template <std::size_t N>
class ValueIndex {
 public:
  // The index of `values` (N floats), appending them to `store` when new.
  std::uint32_t find_or_add(const float* values, std::vector<float>& store) {
    Key key{};
    std::memcpy(key.data(), values, sizeof(float) * N);
    for (auto& k : key)
      if (k == 0x80000000u) k = 0;  // -0 and +0 are one value
    const auto [it, added] = index_.try_emplace(key, std::uint32_t(store.size() / N));
    if (added) store.insert(store.end(), values, values + N);
    return it->second;
  }

 private:
  using Key = std::array<std::uint32_t, N>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (std::uint32_t v : k) h = (h ^ v) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

}  // namespace texmesh
