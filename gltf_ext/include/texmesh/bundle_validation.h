// Checks a bundle against the extension's specification (spec/README.md, "Rules"): the JSON against the
// schemas, then every semantic rule, each violation named by a JSON pointer and a short reason.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace texmesh {

struct Violation {
  int rule = 0;         // the spec's rule number, 1 to 12
  std::string pointer;  // JSON pointer into the glTF document ("" = the document)
  std::string message;
};

struct ValidationOptions {
  bool deep = false;  // also decode every tile at every quality (rule 12), on every core
  // Called on the calling thread after each quality's tiles are decoded, with the count of tiles decoded
  // so far: for progress, and a place to stop (it may throw).
  std::function<void(std::size_t tiles_decoded)> checkpoint;
  // With `deep`: stream_fingerprint of tiles spliced with their quality's tables (in any order) that
  // the caller decoded whole itself. A tile read back as one of those streams has its header's
  // size checked, not its data decoded a second time (the converter's self-check: its ladder decoded
  // every used tile, exactly as a client splices it, to measure its distortion).
  std::vector<std::uint64_t> decodedBefore = {};
};

struct ValidationResult {
  std::vector<Violation> violations;
  std::size_t filesChecked = 0;  // files of the bundle whose size or content was checked
  std::size_t tilesDecoded = 0;  // with `deep`: tiles decoded, here or (decodedBefore) by the caller
};

// Throws UserError when the file cannot be read as glTF at all (missing, unreadable, not JSON, a broken
// GLB container, nesting deeper than 256): then there is nothing to check rules against.
ValidationResult validate_bundle(const std::filesystem::path& file, const ValidationOptions& options = {});

// The same for a core file already in memory, named `name` in messages; its external files resolve in `folder`.
ValidationResult validate_bundle_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name, const std::filesystem::path& folder,
                                       const ValidationOptions& options = {});

}  // namespace texmesh
