#include "obj_parser.h"

#include <charconv>
#include <cmath>
#include <limits>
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

// Splits off the next whitespace-separated token; empty when none is left.
std::string_view next_token(std::string_view& s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && !is_space(s[n])) ++n;
  std::string_view token = s.substr(0, n);
  s.remove_prefix(n);
  return token;
}

class Parser {
 public:
  Parser(const std::string& file, const ObjLimits& limits) : file_(file), limits_(limits) {
    data_.materialNames.push_back("");  // faces before any `usemtl` use the default material
    data_.materialLines.push_back(0);
  }

  void statement(std::string_view body, std::uint64_t line) {
    line_ = line;
    std::string_view rest = body;
    const std::string_view keyword = next_token(rest);
    if (keyword.empty() || keyword.front() == '#') return;
    if (keyword == "v") return vertex(rest);
    if (keyword == "vt") return texcoord(rest);
    if (keyword == "vn") return normal(rest);
    if (keyword == "f" || keyword == "fo") return face(rest);
    if (keyword == "usemtl") return use_material(trim(rest));
    if (keyword == "mtllib") return data_.libraries.push_back({std::string(trim(rest)), line});
    if (keyword == "s") return smoothing(trim(rest));
    if (keyword == "l") return void(++data_.lineElements);
    if (keyword == "p") return void(++data_.pointElements);
    if (keyword == "g" || keyword == "o" || keyword == "mg") return;  // grouping does not change geometry
    ++ignored_[std::string(keyword)];
  }

  // Sizes the arrays from a quick count of statement keywords, so parsing never reallocates them.
  void reserve(std::string_view text) {
    std::size_t v = 0, vt = 0, vn = 0, f = 0;
    for (std::size_t pos = 0; pos < text.size();) {
      while (pos < text.size() && is_space(text[pos])) ++pos;
      if (pos + 1 < text.size()) {
        const char a = text[pos], b = text[pos + 1];
        if (a == 'v') {
          if (is_space(b)) ++v;
          else if (b == 't') ++vt;
          else if (b == 'n') ++vn;
        } else if (a == 'f' && is_space(b)) {
          ++f;
        }
      }
      const std::size_t eol = text.find('\n', pos);
      pos = eol == std::string_view::npos ? text.size() : eol + 1;
    }
    data_.positions.reserve(3 * v);
    data_.texcoords.reserve(2 * vt);
    data_.normals.reserve(3 * vn);
    data_.faces.reserve(f);
    data_.corners.reserve(3 * f);
  }

  ObjData finish() {
    check_forward_references();
    if (!data_.colors.empty() && colored_vertices_ != data_.positions.size() / 3) {
      data_.notices.push_back("vertex colours dropped: only " + std::to_string(colored_vertices_) + " of " +
                              std::to_string(data_.positions.size() / 3) + " vertices have one");
      data_.colors.clear();
    }
    for (const auto& [keyword, count] : ignored_)
      data_.notices.push_back("ignored " + std::to_string(count) + " '" + keyword + "' statement" +
                              (count == 1 ? "" : "s"));
    return std::move(data_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_, line_, problem); }

  double number(std::string_view token) const {
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // from_chars rejects a leading '+'
    double value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec == std::errc::result_out_of_range) fail("number '" + std::string(token) + "' is out of range");
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty())
      fail("malformed number '" + std::string(token) + "'");
    if (!std::isfinite(value)) fail("number '" + std::string(token) + "' is not finite");
    if (std::fabs(value) > std::numeric_limits<float>::max())
      fail("number '" + std::string(token) + "' does not fit a 32-bit float");
    return value;
  }

  // Reads up to `max` numbers (stops at a comment); returns how many were read.
  int numbers(std::string_view rest, double* out, int max) const {
    int n = 0;
    for (std::string_view t = next_token(rest); !t.empty() && t.front() != '#'; t = next_token(rest)) {
      if (n == max) fail("too many numbers (at most " + std::to_string(max) + " expected)");
      out[n++] = number(t);
    }
    return n;
  }

  void vertex(std::string_view rest) {
    double v[6];
    const int n = numbers(rest, v, 6);
    if (n != 3 && n != 4 && n != 6) fail("a vertex needs 3 coordinates (4 with w, 6 with a colour), got " + std::to_string(n));
    for (int i = 0; i < 3; ++i) data_.positions.push_back(static_cast<float>(v[i]));
    if (n == 6) {
      // Colours are kept only when every vertex has one; pad earlier vertices so indices stay aligned.
      data_.colors.resize(data_.positions.size() - 3, 1.0f);
      for (int i = 3; i < 6; ++i) data_.colors.push_back(static_cast<float>(v[i]));
      ++colored_vertices_;
    } else if (!data_.colors.empty()) {
      data_.colors.insert(data_.colors.end(), {1.0f, 1.0f, 1.0f});
    }
    check_count(data_.positions.size() / 3, "vertices");
  }

  void texcoord(std::string_view rest) {
    double v[3] = {0, 0, 0};
    const int n = numbers(rest, v, 3);
    if (n < 1) fail("a texture coordinate needs at least 1 number");
    data_.texcoords.push_back(static_cast<float>(v[0]));
    data_.texcoords.push_back(static_cast<float>(v[1]));
    check_count(data_.texcoords.size() / 2, "texture coordinates");
  }

  void normal(std::string_view rest) {
    double v[3];
    if (numbers(rest, v, 3) != 3) fail("a normal needs 3 numbers");
    for (double x : v) data_.normals.push_back(static_cast<float>(x));
    check_count(data_.normals.size() / 3, "normals");
  }

  void check_count(std::size_t count, const char* what) const {
    if (count >= kNoIndex) fail(std::string("more than 4294967294 ") + what);
  }

  // Resolves one index of a face corner. Positive indices are checked once the whole file is read
  // (some exporters reference vertices defined further down); relative ones must point backwards.
  std::uint32_t index(std::string_view token, std::size_t defined, const char* what) const {
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    long long value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty())
      fail(std::string("malformed ") + what + " index '" + std::string(token) + "'");
    if (value == 0) fail(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    if (value < 0) {
      if (static_cast<unsigned long long>(-value) > defined)
        fail(std::string("relative ") + what + " index " + std::to_string(value) + " points before the first " + what +
             " (" + std::to_string(defined) + " defined so far)");
      return static_cast<std::uint32_t>(static_cast<long long>(defined) + value);
    }
    if (value >= static_cast<long long>(kNoIndex)) fail(std::string(what) + " index " + std::to_string(value) + " is out of range");
    return static_cast<std::uint32_t>(value - 1);
  }

  void face(std::string_view rest) {
    ObjFace f;
    f.firstCorner = static_cast<std::uint32_t>(data_.corners.size());
    f.material = material_;
    f.smoothing = smoothing_;
    f.line = line_;
    bool has_texcoord = false, has_normal = false;
    for (std::string_view t = next_token(rest); !t.empty() && t.front() != '#'; t = next_token(rest)) {
      ObjCorner c;
      const std::size_t s1 = t.find('/');
      c.position = index(t.substr(0, s1), data_.positions.size() / 3, "vertex");
      if (s1 != std::string_view::npos) {
        std::string_view tail = t.substr(s1 + 1);
        const std::size_t s2 = tail.find('/');
        const std::string_view vt = tail.substr(0, s2);
        if (!vt.empty()) c.texcoord = index(vt, data_.texcoords.size() / 2, "texture coordinate");
        if (s2 != std::string_view::npos) {
          const std::string_view vn = tail.substr(s2 + 1);
          if (vn.find('/') != std::string_view::npos) fail("malformed face corner '" + std::string(t) + "'");
          if (!vn.empty()) c.normal = index(vn, data_.normals.size() / 3, "normal");
        }
      }
      if (f.cornerCount == 0) {
        has_texcoord = c.texcoord != kNoIndex;
        has_normal = c.normal != kNoIndex;
      } else if (has_texcoord != (c.texcoord != kNoIndex) || has_normal != (c.normal != kNoIndex)) {
        fail("face corners mix different forms (v, v/vt, v//vn, v/vt/vn) in '" + std::string(t) + "'");
      }
      if (++f.cornerCount > limits_.maxPolygonCorners)
        fail("face has more than " + std::to_string(limits_.maxPolygonCorners) + " corners");
      data_.corners.push_back(c);
    }
    if (f.cornerCount < 3) fail("a face needs at least 3 corners, got " + std::to_string(f.cornerCount));
    if (data_.corners.size() >= kNoIndex) fail("more than 4294967294 face corners");
    data_.faces.push_back(f);
  }

  void use_material(std::string_view name) {
    const auto [it, inserted] = material_ids_.try_emplace(std::string(name), 0);
    if (inserted) {
      it->second = static_cast<std::uint32_t>(data_.materialNames.size());
      data_.materialNames.emplace_back(name);
      data_.materialLines.push_back(line_);
    }
    material_ = it->second;
  }

  void smoothing(std::string_view arg) {
    data_.hasSmoothingStatements = true;
    if (arg == "off" || arg.empty()) {
      smoothing_ = 0;
      return;
    }
    long long group = 0;
    const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), group);
    if (ec != std::errc() || end != arg.data() + arg.size() || group < 0 || group >= kNoIndex)
      fail("malformed smoothing group '" + std::string(arg) + "'");
    smoothing_ = static_cast<std::uint32_t>(group);
  }

  void check_forward_references() {
    const std::size_t nv = data_.positions.size() / 3, nt = data_.texcoords.size() / 2, nn = data_.normals.size() / 3;
    for (const ObjFace& f : data_.faces) {
      line_ = f.line;
      for (std::uint32_t i = 0; i < f.cornerCount; ++i) {
        const ObjCorner& c = data_.corners[f.firstCorner + i];
        if (c.position >= nv)
          fail("vertex index " + std::to_string(c.position + 1) + " is out of range (the file has " + std::to_string(nv) + ")");
        if (c.texcoord != kNoIndex && c.texcoord >= nt)
          fail("texture coordinate index " + std::to_string(c.texcoord + 1) + " is out of range (the file has " +
               std::to_string(nt) + ")");
        if (c.normal != kNoIndex && c.normal >= nn)
          fail("normal index " + std::to_string(c.normal + 1) + " is out of range (the file has " + std::to_string(nn) + ")");
      }
    }
  }

  const std::string& file_;
  const ObjLimits& limits_;
  ObjData data_;
  std::uint64_t line_ = 0;
  std::uint32_t material_ = 0;
  std::uint32_t smoothing_ = 1;  // until an `s` statement says otherwise, faces are smooth
  std::size_t colored_vertices_ = 0;
  std::map<std::string, std::uint32_t> material_ids_{{"", 0}};
  std::map<std::string, std::uint64_t> ignored_;
};

}  // namespace

ObjData parse_obj(std::string_view text, const std::string& file, const ObjLimits& limits,
                  const ByteProgressReport& progress) {
  Parser parser(file, limits);
  ByteProgress reporter(progress);
  parser.reserve(text);
  std::uint64_t line = 0;
  std::string joined;  // a statement continued with a trailing backslash
  std::uint64_t joined_line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    reporter.at(pos);
    if (raw.find('\0') != std::string_view::npos) throw InputError(file, line, "contains a NUL byte (binary data, not OBJ text)");
    std::string_view content = trim(raw);
    if (!content.empty() && content.back() == '\\') {
      if (joined.empty()) joined_line = line;
      joined.append(content.substr(0, content.size() - 1)).push_back(' ');
      continue;
    }
    if (!joined.empty()) {
      joined.append(content);
      parser.statement(joined, joined_line);
      joined.clear();
    } else {
      parser.statement(content, line);
    }
  }
  if (!joined.empty()) parser.statement(joined, joined_line);
  return parser.finish();
}

}  // namespace texmesh
