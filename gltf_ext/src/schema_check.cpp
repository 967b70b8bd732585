#include "schema_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "schema_files.h"

namespace texmesh {
namespace {

using nlohmann::json;

const json& schema(const std::string& name) {
  static const std::map<std::string, json> parsed = [] {
    std::map<std::string, json> m;
    for (const SchemaFile& f : schema_files()) m.emplace(std::string(f.name), json::parse(f.text));
    return m;
  }();
  const auto it = parsed.find(name);
  if (it == parsed.end()) throw std::logic_error("no schema file " + name);
  return it->second;
}

std::string type_of(const json& v) {
  if (v.is_object()) return "object";
  if (v.is_array()) return "array";
  if (v.is_string()) return "string";
  if (v.is_boolean()) return "boolean";
  if (v.is_null()) return "null";
  return "number";
}

bool is_integer(const json& v) {
  if (v.is_number_integer()) return true;
  return v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>();
}

bool has_type(const json& v, const std::string& type) {
  if (type == "integer") return is_integer(v);
  if (type == "number") return v.is_number();
  return type_of(v) == type;
}

std::string number_text(double x) {
  json j = x;
  if (std::floor(x) == x && std::fabs(x) < 1e15) j = static_cast<long long>(x);
  return j.dump();
}

// JSON pointer escaping of one reference token (RFC 6901).
std::string token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

void check(const json& v, const json& s, const std::string& ptr, std::vector<SchemaViolation>& out) {
  if (s.contains("$ref")) {
    check(v, schema(s["$ref"].get<std::string>()), ptr, out);
    return;
  }
  if (s.contains("type")) {
    const std::string want = s["type"].get<std::string>();
    if (!has_type(v, want)) {
      out.push_back({ptr, "must be " + std::string(want == "integer" || want == "array" || want == "object" ? "an " : "a ") + want + ", not " +
                              (v.is_number() ? std::string("a non-integer number") : type_of(v))});
      return;  // the other keywords assume the type
    }
  }
  if (s.contains("anyOf")) {
    std::string alternatives;
    bool any = false;
    for (const json& alt : s["anyOf"]) {
      std::vector<SchemaViolation> sub;
      check(v, alt, ptr, sub);
      if (sub.empty()) {
        any = true;
        break;
      }
      alternatives += (alternatives.empty() ? "" : ", or ") + sub.front().pointer.substr(ptr.size()) + " " + sub.front().message;
    }
    if (!any) out.push_back({ptr, "matches no alternative: " + alternatives});
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    if (s.contains("minimum") && x < s["minimum"].get<double>()) out.push_back({ptr, "must be at least " + number_text(s["minimum"].get<double>())});
    if (s.contains("maximum") && x > s["maximum"].get<double>()) out.push_back({ptr, "must be at most " + number_text(s["maximum"].get<double>())});
    if (s.contains("exclusiveMinimum") && !(x > s["exclusiveMinimum"].get<double>()))
      out.push_back({ptr, "must be greater than " + number_text(s["exclusiveMinimum"].get<double>())});
    if (s.contains("multipleOf") && std::fmod(x, s["multipleOf"].get<double>()) != 0)
      out.push_back({ptr, "must be a multiple of " + number_text(s["multipleOf"].get<double>())});
  }
  if (v.is_string() && s.contains("minLength") && v.get<std::string>().size() < s["minLength"].get<std::size_t>())
    out.push_back({ptr, "must not be empty"});
  if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end()) {
    std::string allowed;
    for (const json& e : s["enum"]) allowed += (allowed.empty() ? "" : ", ") + e.dump();
    out.push_back({ptr, "must be one of " + allowed});
  }
  if (v.is_array()) {
    if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
      out.push_back({ptr, "must have at least " + std::to_string(s["minItems"].get<std::size_t>()) + " item(s)"});
    if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>())
      out.push_back({ptr, "must have at most " + std::to_string(s["maxItems"].get<std::size_t>()) + " items"});
    if (s.contains("items"))
      for (std::size_t i = 0; i < v.size() && out.size() < 1000; ++i) check(v[i], s["items"], ptr + "/" + std::to_string(i), out);
  }
  if (v.is_object()) {
    if (s.contains("minProperties") && v.size() < s["minProperties"].get<std::size_t>()) out.push_back({ptr, "must not be empty"});
    if (s.contains("required"))
      for (const json& name : s["required"])
        if (!v.contains(name.get<std::string>())) out.push_back({ptr + "/" + token(name.get<std::string>()), "required property is missing"});
    if (s.contains("dependentRequired"))
      for (auto dep = s["dependentRequired"].begin(); dep != s["dependentRequired"].end(); ++dep)
        if (v.contains(dep.key()))
          for (const json& name : dep.value())
            if (!v.contains(name.get<std::string>()))
              out.push_back({ptr + "/" + token(name.get<std::string>()), "required property is missing (" + dep.key() + " needs it)"});
    const json* props = s.contains("properties") ? &s["properties"] : nullptr;
    for (auto it = v.begin(); it != v.end() && out.size() < 1000; ++it) {
      const std::string child = ptr + "/" + token(it.key());
      if (props && props->contains(it.key())) check(it.value(), (*props)[it.key()], child, out);
      else if (s.contains("additionalProperties") && s["additionalProperties"].is_object()) check(it.value(), s["additionalProperties"], child, out);
    }
  }
}

const std::set<std::string> kSupported = {"$schema", "$id", "$ref", "anyOf", "dependentRequired", "title", "description", "default", "type", "properties", "required",
                                          "additionalProperties", "items", "minItems", "maxItems", "minProperties", "minimum", "maximum",
                                          "exclusiveMinimum", "multipleOf", "minLength", "enum"};

void collect_unsupported(const json& s, std::vector<std::string>& out) {
  if (!s.is_object()) return;
  for (auto it = s.begin(); it != s.end(); ++it) {
    if (!kSupported.count(it.key())) out.push_back(it.key());
    if (it.key() == "properties")
      for (const auto& p : it.value()) collect_unsupported(p, out);
    else if (it.key() == "items" || it.key() == "additionalProperties")
      collect_unsupported(it.value(), out);
    else if (it.key() == "anyOf")
      for (const auto& alt : it.value()) collect_unsupported(alt, out);
  }
}

}  // namespace

std::vector<SchemaViolation> check_schema(const json& value, const std::string& schema_name, const std::string& pointer) {
  std::vector<SchemaViolation> out;
  check(value, schema(schema_name), pointer, out);
  return out;
}

std::vector<std::string> unsupported_schema_keywords(const std::string& schema_name) {
  std::vector<std::string> out;
  collect_unsupported(schema(schema_name), out);
  return out;
}

}  // namespace texmesh
