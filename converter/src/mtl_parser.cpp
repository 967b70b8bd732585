#include "mtl_parser.h"

#include <charconv>
#include <cmath>
#include <map>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool is_number(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && ec == std::errc() && end == t.data() + t.size();
}

std::string_view next_token(std::string_view& s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && !is_space(s[n])) ++n;
  std::string_view token = s.substr(0, n);
  s.remove_prefix(n);
  return token;
}

// How many arguments each texture-map option takes (MTL spec, "Options for texture map statements").
int option_arity(std::string_view option) {
  static const std::map<std::string_view, int> arity = {
      {"-blendu", 1}, {"-blendv", 1}, {"-bm", 1}, {"-boost", 1}, {"-cc", 1}, {"-clamp", 1}, {"-imfchan", 1},
      {"-mm", 2},     {"-o", 3},      {"-s", 3},  {"-t", 3},     {"-texres", 1}, {"-type", 1}};
  const auto it = arity.find(option);
  return it == arity.end() ? -1 : it->second;
}

class MtlParser {
 public:
  explicit MtlParser(const std::string& file) : file_(file) {}

  void statement(std::string_view body, std::uint64_t line) {
    line_ = line;
    std::string_view rest = body;
    const std::string_view keyword = next_token(rest);
    if (keyword.empty() || keyword.front() == '#') return;
    if (keyword == "newmtl") {
      lib_.materials.push_back({});
      lib_.materials.back().name = std::string(trim(rest));
      has_d_ = false;
      return;
    }
    if (lib_.materials.empty()) fail("'" + std::string(keyword) + "' before the first 'newmtl'");
    MtlMaterial& m = lib_.materials.back();
    if (keyword == "Kd") return diffuse(rest, m);
    if (keyword == "d") {
      has_d_ = true;  // `d` wins over `Tr`, which some exporters write inverted
      m.opacity = clamp01(first_number(rest));
      return;
    }
    if (keyword == "Tr") {
      if (!has_d_) m.opacity = clamp01(1.0f - first_number(rest));
      return;
    }
    if (keyword == "map_Kd") return diffuse_map(rest, m);
    ++ignored_[std::string(keyword)];
  }

  MtlLibrary finish() {
    for (const auto& [keyword, count] : ignored_)
      if (!is_ordinary(keyword))
        lib_.notices.push_back(file_ + ": ignored " + std::to_string(count) + " '" + keyword + "' statement" + (count == 1 ? "" : "s"));
    return std::move(lib_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_, line_, problem); }

  // Statements of lighting models glTF's metallic-roughness material has no use for; not worth a notice.
  static bool is_ordinary(const std::string& k) {
    static const char* known[] = {"Ka", "Ks", "Ke", "Ns", "Ni", "illum", "Tf", "map_Ka", "map_Ks", "map_Ns", "Km", "sharpness"};
    for (const char* s : known)
      if (k == s) return true;
    return false;
  }

  static float clamp01(float v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

  float number(std::string_view token) const {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size() || token.empty() || !std::isfinite(v))
      fail("malformed number '" + std::string(token) + "'");
    return static_cast<float>(v);
  }

  float first_number(std::string_view rest) const {
    const std::string_view t = next_token(rest);
    if (t.empty()) fail("missing number");
    return number(t);
  }

  void diffuse(std::string_view rest, MtlMaterial& m) {
    std::string_view probe = rest;
    const std::string_view first = next_token(probe);
    if (first == "spectral" || first == "xyz") {
      ++ignored_["Kd " + std::string(first)];
      return;
    }
    float v[3];
    int n = 0;
    for (std::string_view t = next_token(rest); !t.empty() && n < 3; t = next_token(rest)) v[n++] = number(t);
    if (n == 0) fail("'Kd' needs a colour");
    if (n == 1) v[1] = v[2] = v[0];  // one number means grey
    if (n == 2) fail("'Kd' needs 1 or 3 numbers");
    for (int i = 0; i < 3; ++i) m.diffuse[static_cast<std::size_t>(i)] = clamp01(v[i]);
  }

  void diffuse_map(std::string_view rest, MtlMaterial& m) {
    rest = trim(rest);
    // Options come first; the file name is the rest of the line (it may contain spaces).
    while (!rest.empty() && rest.front() == '-') {
      std::string_view probe = rest;
      const std::string_view option = next_token(probe);
      const int arity = option_arity(option);
      if (arity < 0) break;  // a file name starting with '-'
      for (int i = 0; i < arity; ++i) {
        std::string_view save = probe;
        const std::string_view arg = next_token(probe);
        // -o/-s/-t take 1 to 3 numbers: stop at the first token that is not one.
        if (arity == 3 && i > 0 && !is_number(arg)) {
          probe = save;
          break;
        }
      }
      if (option != "-bm" && option != "-imfchan" && option != "-type") ++ignored_["map_Kd " + std::string(option)];
      rest = trim(probe);
    }
    if (rest.empty()) fail("'map_Kd' without a file name");
    m.diffuseMap = std::string(rest);
    for (char& c : m.diffuseMap)
      if (c == '\\') c = '/';  // Windows exporters write .\texture.jpg
    m.diffuseMapLine = line_;
  }

  const std::string& file_;
  MtlLibrary lib_;
  std::uint64_t line_ = 0;
  bool has_d_ = false;
  std::map<std::string, std::uint64_t> ignored_;
};

}  // namespace

MtlLibrary parse_mtl(std::string_view text, const std::string& file, const ByteProgressReport& progress) {
  MtlParser parser(file);
  ByteProgress reporter(progress);
  std::uint64_t line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    reporter.at(pos);
    if (raw.find('\0') != std::string_view::npos) throw InputError(file, line, "contains a NUL byte (binary data, not MTL text)");
    parser.statement(trim(raw), line);
  }
  return parser.finish();
}

}  // namespace texmesh
