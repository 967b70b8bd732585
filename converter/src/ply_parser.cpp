#include "ply_parser.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> type_named(std::string_view n) {
  if (n == "char" || n == "int8") return Type::Int8;
  if (n == "uchar" || n == "uint8") return Type::UInt8;
  if (n == "short" || n == "int16") return Type::Int16;
  if (n == "ushort" || n == "uint16") return Type::UInt16;
  if (n == "int" || n == "int32") return Type::Int32;
  if (n == "uint" || n == "uint32") return Type::UInt32;
  if (n == "float" || n == "float32") return Type::Float32;
  if (n == "double" || n == "float64") return Type::Float64;
  return std::nullopt;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16:
    case Type::UInt16: return 2;
    case Type::Float64: return 8;
    default: return 4;
  }
}

bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

// What a property means to the scan.
enum class Role { None, X, Y, Z, NX, NY, NZ, Red, Green, Blue, U, V, VertexIndices, Texcoords, TexNumber };

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type countType = Type::UInt8;
  Role role = Role::None;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::uint64_t line = 0;
};

Role vertex_role(const std::string& n) {
  if (n == "x") return Role::X;
  if (n == "y") return Role::Y;
  if (n == "z") return Role::Z;
  if (n == "nx") return Role::NX;
  if (n == "ny") return Role::NY;
  if (n == "nz") return Role::NZ;
  if (n == "red" || n == "r") return Role::Red;
  if (n == "green" || n == "g") return Role::Green;
  if (n == "blue" || n == "b") return Role::Blue;
  if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") return Role::U;
  if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") return Role::V;
  return Role::None;
}

Role face_role(const std::string& n) {
  if (n == "vertex_indices" || n == "vertex_index") return Role::VertexIndices;
  if (n == "texcoord") return Role::Texcoords;
  if (n == "texnumber") return Role::TexNumber;
  return Role::None;
}

enum class Format { Ascii, Little, Big };

// Values one by one, from ASCII tokens or binary bytes, each checked against its type.
class ValueReader {
 public:
  ValueReader(std::span<const std::uint8_t> bytes, std::size_t start, Format format, const std::string& file, std::uint64_t line)
      : bytes_(bytes), at_(start), format_(format), file_(file), line_(line) {}

  double next(Type t, const char* what) {
    return format_ == Format::Ascii ? next_text(t, what) : next_binary(t, what);
  }
  std::size_t offset() const { return at_; }
  std::uint64_t line() const { return format_ == Format::Ascii ? line_ : 0; }
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_, line(), problem); }

 private:
  double next_text(Type t, const char* what) {
    while (at_ < bytes_.size() && (bytes_[at_] == ' ' || bytes_[at_] == '\t' || bytes_[at_] == '\r' || bytes_[at_] == '\n')) {
      if (bytes_[at_] == '\n') ++line_;
      ++at_;
    }
    const std::size_t start = at_;
    while (at_ < bytes_.size() && !(bytes_[at_] == ' ' || bytes_[at_] == '\t' || bytes_[at_] == '\r' || bytes_[at_] == '\n')) ++at_;
    if (start == at_) fail(std::string("the file ends inside the data (expected ") + what + ")");
    const char* first = reinterpret_cast<const char*>(bytes_.data() + start);
    const char* last = first + (at_ - start);
    double v = 0;
    const auto [end, ec] = std::from_chars(first + (*first == '+' ? 1 : 0), last, v);
    if (ec != std::errc() || end != last || !std::isfinite(v)) fail(std::string(what) + " '" + std::string(first, last) + "' is not a finite number");
    check_range(v, t, what);
    return v;
  }

  double next_binary(Type t, const char* what) {
    const std::size_t n = size_of(t);
    if (bytes_.size() - at_ < n) fail(std::string("the file ends inside the data (expected ") + what + ")");
    std::uint8_t b[8];
    for (std::size_t i = 0; i < n; ++i) b[i] = bytes_[at_ + (format_ == Format::Little ? i : n - 1 - i)];
    at_ += n;
    double v = 0;
    switch (t) {
      case Type::Int8: v = double(static_cast<std::int8_t>(b[0])); break;
      case Type::UInt8: v = double(b[0]); break;
      case Type::Int16: v = double(static_cast<std::int16_t>(b[0] | (b[1] << 8))); break;
      case Type::UInt16: v = double(std::uint16_t(b[0] | (b[1] << 8))); break;
      case Type::Int32: {
        std::int32_t i;
        std::memcpy(&i, b, 4);
        v = double(i);
        break;
      }
      case Type::UInt32: {
        std::uint32_t i;
        std::memcpy(&i, b, 4);
        v = double(i);
        break;
      }
      case Type::Float32: {
        float f;
        std::memcpy(&f, b, 4);
        v = double(f);
        break;
      }
      case Type::Float64: std::memcpy(&v, b, 8); break;
    }
    if (!std::isfinite(v)) fail(std::string(what) + " is not a finite number");
    return v;
  }

  void check_range(double v, Type t, const char* what) const {
    double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
    switch (t) {
      case Type::Int8: lo = -128, hi = 127; break;
      case Type::UInt8: lo = 0, hi = 255; break;
      case Type::Int16: lo = -32768, hi = 32767; break;
      case Type::UInt16: lo = 0, hi = 65535; break;
      case Type::Int32: lo = -2147483648.0, hi = 2147483647.0; break;
      case Type::UInt32: lo = 0, hi = 4294967295.0; break;
      case Type::Float32: lo = -double(std::numeric_limits<float>::max()), hi = double(std::numeric_limits<float>::max()); break;
      case Type::Float64: break;
    }
    if (v < lo || v > hi || (is_integer(t) && v != std::floor(v))) fail(std::string(what) + " is outside its declared type");
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t at_;
  Format format_;
  const std::string& file_;
  std::uint64_t line_;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::vector<std::string> textureFiles;
  std::size_t dataStart = 0;
  std::uint64_t dataLine = 1;
};

std::vector<std::string> words(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.emplace_back(line.substr(start, i - start));
  }
  return out;
}

Header parse_header(std::span<const std::uint8_t> bytes, const std::string& file) {
  Header h;
  std::size_t at = 0;
  std::uint64_t line_number = 0;
  constexpr std::size_t kMaxHeader = 1 << 20;
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (at >= bytes.size() || at > kMaxHeader) return std::nullopt;
    const std::size_t start = at;
    while (at < bytes.size() && bytes[at] != '\n') ++at;
    std::size_t end = at;
    if (at < bytes.size()) ++at;  // past the newline
    if (end > start && bytes[end - 1] == '\r') --end;
    ++line_number;
    return std::string_view(reinterpret_cast<const char*>(bytes.data() + start), end - start);
  };
  const auto magic = next_line();
  if (!magic || *magic != "ply") throw InputError(file, 0, "not a PLY file (it does not start with 'ply')");
  bool have_format = false;
  while (true) {
    const auto line = next_line();
    if (!line) throw InputError(file, 0, "the header has no end_header line within its first MiB");
    const std::vector<std::string> w = words(*line);
    if (w.empty()) continue;
    auto fail = [&](const std::string& problem) { throw InputError(file, line_number, problem); };
    if (w[0] == "end_header") break;
    if (w[0] == "comment" || w[0] == "obj_info") {
      // Texture names may hold spaces: the rest of the line after the keyword.
      if (w[0] == "comment" && w.size() >= 3 && (w[1] == "TextureFile" || w[1] == "texturefile")) {
        const std::size_t key = line->find(w[1]);
        std::string name(line->substr(key + w[1].size()));
        while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.erase(name.begin());
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
        h.textureFiles.push_back(name);
      }
      continue;
    }
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (w[1] == "ascii") h.format = Format::Ascii;
      else if (w[1] == "binary_little_endian") h.format = Format::Little;
      else if (w[1] == "binary_big_endian") h.format = Format::Big;
      else fail("unknown format '" + w[1] + "'");
      have_format = true;
    } else if (w[0] == "element") {
      char* end = nullptr;
      if (w.size() != 3) fail("expected 'element NAME COUNT'");
      const unsigned long long count = std::strtoull(w[2].c_str(), &end, 10);
      if (*end != '\0' || w[2][0] == '-') fail("element count '" + w[2] + "' is not a whole number");
      h.elements.push_back({w[1], count, {}, line_number});
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail("a property before any element");
      Element& e = h.elements.back();
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto count_type = type_named(w[2]), item_type = type_named(w[3]);
        if (!count_type || !item_type) fail("unknown type in 'property list " + w[2] + " " + w[3] + "'");
        if (!is_integer(*count_type)) fail("a list's count type must be an integer type");
        p = {w[4], *item_type, true, *count_type, Role::None};
      } else if (w.size() == 3) {
        const auto type = type_named(w[1]);
        if (!type) fail("unknown type '" + w[1] + "'");
        p = {w[2], *type, false, Type::UInt8, Role::None};
      } else {
        fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      p.role = e.name == "vertex" ? (p.list ? Role::None : vertex_role(p.name)) : e.name == "face" ? face_role(p.name) : Role::None;
      if ((p.role == Role::VertexIndices || p.role == Role::Texcoords) && !p.list) fail("face property '" + p.name + "' must be a list");
      if (p.role == Role::TexNumber && p.list) fail("face property 'texnumber' must not be a list");
      e.properties.push_back(p);
    } else {
      fail("unknown header keyword '" + w[0] + "'");
    }
  }
  if (!have_format) throw InputError(file, 0, "the header has no format line");
  h.dataStart = at;
  h.dataLine = line_number + 1;
  return h;
}

}  // namespace

PlyData parse_ply(std::span<const std::uint8_t> bytes, const std::string& file, const PlyLimits& limits, const ByteProgressReport& report) {
  const Header h = parse_header(bytes, file);
  PlyData d;
  d.textureFiles = h.textureFiles;
  const std::size_t data_bytes = bytes.size() - h.dataStart;
  ValueReader in(bytes, h.dataStart, h.format, file, h.dataLine);
  ByteProgress progress(report);
  std::uint64_t vertices = 0;
  bool seen_vertex = false, seen_face = false;
  for (const Element& e : h.elements) {
    // Every element takes at least a byte per value (a digit, or a binary byte): a count the rest of the
    // file cannot hold is refused before anything is allocated for it.
    std::uint64_t minimum = 0;
    for (const Property& p : e.properties) minimum += p.list ? size_of(p.countType) : (h.format == Format::Ascii ? 1 : size_of(p.type));
    if (e.count && (minimum == 0 || e.count > data_bytes / minimum))
      throw InputError(file, h.format == Format::Ascii ? e.line : 0,
                       "element '" + e.name + "' declares " + std::to_string(e.count) + " entries, more than the file's " + std::to_string(data_bytes) +
                           " data bytes can hold");
    const bool is_vertex = e.name == "vertex" && !seen_vertex, is_face = e.name == "face" && !seen_face;
    if (!is_vertex && !is_face) ++d.otherElements;
    if (is_vertex) {
      seen_vertex = true;
      vertices = e.count;
      if (vertices >= 0xFFFFFFFFull) throw InputError(file, 0, "more vertices than a bundle holds (2^32)");
      bool has[16] = {};
      for (const Property& p : e.properties) has[int(p.role)] = true;
      if (!has[int(Role::X)] || !has[int(Role::Y)] || !has[int(Role::Z)]) throw InputError(file, e.line, "the vertex element has no x, y and z");
      const bool normals = has[int(Role::NX)] && has[int(Role::NY)] && has[int(Role::NZ)];
      const bool colors = has[int(Role::Red)] && has[int(Role::Green)] && has[int(Role::Blue)];
      const bool uvs = has[int(Role::U)] && has[int(Role::V)];
      d.positions.resize(vertices * 3);
      if (normals) d.normals.resize(vertices * 3);
      if (colors) d.colors.resize(vertices * 3);
      if (uvs) d.texcoords.resize(vertices * 2);
      for (std::uint64_t v = 0; v < vertices; ++v) {
        for (const Property& p : e.properties) {
          if (p.list) {
            const double n = in.next(p.countType, "a list length");
            for (double k = 0; k < n; ++k) in.next(p.type, "a list item");
            continue;
          }
          const double x = in.next(p.type, p.name.c_str());
          const double colour = is_integer(p.type) ? x / (p.type == Type::UInt16 ? 65535.0 : 255.0) : x;
          switch (p.role) {
            case Role::X: case Role::Y: case Role::Z: d.positions[3 * v + std::size_t(int(p.role) - int(Role::X))] = float(x); break;
            case Role::NX: case Role::NY: case Role::NZ: if (normals) d.normals[3 * v + std::size_t(int(p.role) - int(Role::NX))] = float(x); break;
            case Role::Red: case Role::Green: case Role::Blue: if (colors) d.colors[3 * v + std::size_t(int(p.role) - int(Role::Red))] = float(colour); break;
            case Role::U: case Role::V: if (uvs) d.texcoords[2 * v + std::size_t(int(p.role) - int(Role::U))] = float(x); break;
            default: break;
          }
        }
        progress.at(in.offset());
      }
      continue;
    }
    bool has_indices = false, has_texcoords = false, has_texnumber = false;
    if (is_face) {
      seen_face = true;
      for (const Property& p : e.properties) {
        has_indices |= p.role == Role::VertexIndices;
        has_texcoords |= p.role == Role::Texcoords;
        has_texnumber |= p.role == Role::TexNumber;
      }
      if (!has_indices) throw InputError(file, e.line, "the face element has no vertex_indices list");
      if (!seen_vertex) throw InputError(file, e.line, "faces come before the vertex element");
    }
    for (std::uint64_t f = 0; f < e.count; ++f) {
      std::size_t first = d.corners.size(), first_uv = d.cornerTexcoords.size();
      std::int32_t texnumber = 0;
      for (const Property& p : e.properties) {
        if (!p.list) {
          const double x = in.next(p.type, p.name.c_str());
          if (is_face && p.role == Role::TexNumber) {
            if (x < 0 || x > 65535) in.fail("texnumber " + std::to_string(x) + " is not a texture number");
            texnumber = std::int32_t(x);
          }
          continue;
        }
        const double n = in.next(p.countType, "a list length");
        if (n < 0) in.fail("a negative list length");
        const bool indices = is_face && p.role == Role::VertexIndices, uvs = is_face && p.role == Role::Texcoords;
        if ((indices || uvs) && n > double(uvs ? 2 * limits.maxFaceCorners : limits.maxFaceCorners))
          in.fail("a face with " + std::to_string(std::uint64_t(n)) + (uvs ? " texcoord values" : " corners") + ", more than the limit of " +
                  std::to_string(limits.maxFaceCorners) + " corners");
        for (double k = 0; k < n; ++k) {
          const double x = in.next(p.type, indices ? "a vertex index" : "a list item");
          if (indices) {
            if (x < 0 || x >= double(vertices)) in.fail("vertex index " + std::to_string(std::int64_t(x)) + " is outside the " + std::to_string(vertices) + " vertices");
            d.corners.push_back(std::uint32_t(x));
          } else if (uvs) {
            d.cornerTexcoords.push_back(float(x));
          }
        }
      }
      if (!is_face) continue;
      const std::size_t count = d.corners.size() - first;
      if (has_texcoords && d.cornerTexcoords.size() - first_uv != 2 * count)
        in.fail("a face's texcoord list holds " + std::to_string(d.cornerTexcoords.size() - first_uv) + " values for its " + std::to_string(count) + " corners");
      if (count < 3) {  // a point or an edge, not a face
        d.corners.resize(first);
        d.cornerTexcoords.resize(first_uv);
        ++d.facesDropped;
        continue;
      }
      if (d.corners.size() >= 0xFFFFFFFFull) in.fail("more face corners than a bundle holds (2^32)");
      d.faceStarts.push_back(std::uint32_t(first));
      if (has_texnumber) d.faceTexture.push_back(texnumber);
      progress.at(in.offset());
    }
  }
  d.faceStarts.push_back(std::uint32_t(d.corners.size()));
  if (!seen_vertex) throw InputError(file, 0, "no vertex element");
  return d;
}

}  // namespace texmesh
