// The semantic rules 2 to 10 and 12 of spec/README.md, on a bundle whose JSON already passed the schemas
// and whose byte ranges were checked (bundle_validation.cpp).
#pragma once

#include <tiny_gltf.h>

#include <filesystem>

#include "texmesh/bundle_uri.h"
#include "texmesh/bundle_validation.h"
#include "texmesh/extension.h"

namespace texmesh {

class RuleSink {
 public:
  explicit RuleSink(ValidationResult& result) : result_(result) {}
  void add(int rule, std::string pointer, std::string message) { result_.violations.push_back({rule, std::move(pointer), std::move(message)}); }
  // A typed reader's "<json pointer>: <reason>" error, back into its parts (`fallback` when it has no pointer).
  void add_reader_error(int rule, const std::string& what, const std::string& fallback) {
    const auto sep = what.find(": ");
    if (!what.empty() && what.front() == '/' && sep != std::string::npos) add(rule, what.substr(0, sep), what.substr(sep + 2));
    else add(rule, fallback, what);
  }
  ValidationResult& result() { return result_; }

 private:
  ValidationResult& result_;
};

inline const std::string kExtensionPointer = std::string("/extensions/") + kExtensionName;

// A file's size, or UINT64_MAX when it is missing or not a plain file inside the bundle's folder.
std::uint64_t file_size_or_max(ConfinedFolder& folder, const std::filesystem::path& file);
// A file's bytes (empty when it cannot be read).
std::vector<std::uint8_t> read_all(const std::filesystem::path& file);

void check_level_rules(const tinygltf::Model& model, const StreamingExtension& ext, RuleSink& sink);
void check_texture_rules(const tinygltf::Model& model, const StreamingExtension& ext, const std::filesystem::path& folder,
                         const ValidationOptions& options, RuleSink& sink);

}  // namespace texmesh
