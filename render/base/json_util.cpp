#include "render/base/json_util.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "render/base/error.h"
#include "render/base/schema.h"

namespace fluorosim {

std::string describeJson(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "\"" + s + "\"";
    }
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    default: return v.dump();
  }
}

JsonNode JsonNode::operator[](const char* key) const {
  std::string p = path_.empty() ? std::string(key) : path_ + "." + key;
  if (!has(key)) throw Error(formatError(file_, p, "missing required key"));
  return JsonNode(v_->at(key), file_, p);
}

JsonNode JsonNode::operator[](size_t index) const {
  return JsonNode(v_->at(index), file_, path_ + "[" + std::to_string(index) + "]");
}

void JsonNode::fail(const std::string& problem) const { fluorosim::fail(file_, path_, problem); }

void JsonNode::expected(const std::string& what) const { fail("expected " + what + ", got " + describeJson(*v_)); }

namespace {
template <class List>
void requireKeys(const JsonNode& node, const List& allowed) {
  if (!node.value().is_object()) node.expected("an object");
  for (auto it = node.value().begin(); it != node.value().end(); ++it) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string p = node.path().empty() ? it.key() : node.path() + "." + it.key();
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
      throw Error(formatError(node.file(), p, "unknown key (known keys here: " + known + ")"));
    }
  }
}

template <class List>
std::string oneOfList(const JsonNode& node, const List& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + std::string("\"") + c + "\"";
  if (!node.value().is_string()) node.expected("one of " + list);
  std::string s = node.value().get<std::string>();
  for (const auto& c : choices)
    if (s == c) return s;
  node.expected("one of " + list);
}
}  // namespace

void JsonNode::requireObject(std::initializer_list<const char*> allowed) const { requireKeys(*this, allowed); }
void requireObject(const JsonNode& node, const std::vector<std::string>& allowed) { requireKeys(node, allowed); }

void JsonNode::requireArray() const {
  if (!v_->is_array()) expected("an array");
}

double JsonNode::number() const {
  if (!v_->is_number()) expected("a number");
  double d = v_->get<double>();
  if (!std::isfinite(d)) expected("a finite number");
  return d;
}

double JsonNode::positive() const {
  double d = number();
  if (!(d > 0)) expected("a positive number");
  return d;
}

double JsonNode::nonNegative() const {
  double d = number();
  if (!(d >= 0)) expected("a number >= 0");
  return d;
}

long long JsonNode::integer() const {
  if (!v_->is_number_integer() && !(v_->is_number_float() && std::floor(v_->get<double>()) == v_->get<double>()))
    expected("an integer");
  double d = v_->get<double>();
  if (std::fabs(d) > 9.0e15) expected("an integer of reasonable size");
  return v_->is_number_integer() ? v_->get<long long>() : static_cast<long long>(d);
}

bool JsonNode::boolean() const {
  if (!v_->is_boolean()) expected("true or false");
  return v_->get<bool>();
}

std::string JsonNode::string() const {
  if (!v_->is_string()) expected("a string");
  return v_->get<std::string>();
}

std::string JsonNode::oneOf(std::initializer_list<const char*> choices) const { return oneOfList(*this, choices); }
std::string oneOf(const JsonNode& node, const std::vector<std::string>& choices) { return oneOfList(node, choices); }

std::vector<double> JsonNode::numbers(size_t count) const {
  std::string what = count ? "an array of " + std::to_string(count) + " numbers" : "a non-empty array of numbers";
  if (!v_->is_array() || (count && v_->size() != count) || v_->empty()) expected(what);
  std::vector<double> out;
  for (size_t i = 0; i < v_->size(); ++i) out.push_back((*this)[i].number());
  return out;
}

std::array<double, 3> JsonNode::vec3() const {
  auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

Json parseJsonText(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // Convert the byte offset to line and column.
    size_t off = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    size_t line = 1, col = 1;
    for (size_t i = 0; i < off; ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    std::string what = e.what();
    auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw Error(formatError(file, "line " + std::to_string(line) + ", column " + std::to_string(col),
                            "invalid JSON (" + what + ")"));
  } catch (const Json::exception& e) {  // not a syntax error: e.g. out_of_range.406, a number too large for a double
    std::string what = e.what();
    auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    throw Error(formatError(file, "", "invalid JSON (" + what + ")"));
  }
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(formatError(path, "", "cannot open file for reading"));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(formatError(path, "", "read error"));
  return ss.str();
}

namespace {

// The value a key path names (created nowhere); errors name the file and the path.
template <class J>
J& jsonAtPath(J& doc, const std::string& path, const std::string& file) {
  auto fail = [&](const std::string& why) -> J& { throw Error(file + ": " + path + ": " + why); };
  J* v = &doc;
  size_t i = 0;
  if (path.empty()) fail("empty key path");
  while (i < path.size()) {
    if (path[i] == '[') {
      size_t close = path.find(']', i);
      if (close == std::string::npos) fail("expected ']'");
      std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        fail("expected an index in [ ]");
      size_t k = std::stoul(digits);
      if (!v->is_array() || k >= v->size()) return fail("no element [" + digits + "] in the scene");
      v = &(*v)[k];
      i = close + 1;
    } else {
      if (path[i] == '.') {
        if (i == 0) fail("a key path starts with a key");
        ++i;
      }
      size_t end = path.find_first_of(".[", i);
      std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (key.empty()) fail("empty key in the path");
      if (!v->is_object() || !v->contains(key))
        return fail("not in the scene (write the key in the file: its value there is the starting point)");
      v = &(*v)[key];
      i = end == std::string::npos ? path.size() : end;
    }
  }
  if (!v->is_number()) fail("expected a number there, got " + describeJson(*v));
  return *v;
}

}  // namespace

double jsonPathNumber(const Json& doc, const std::string& path, const std::string& file) {
  return jsonAtPath(doc, path, file).template get<double>();
}

void setJsonPathNumber(Json& doc, const std::string& path, double value, const std::string& file) {
  jsonAtPath(doc, path, file) = value;
}

Json readJsonFile(const std::string& path) { return parseJsonText(readFileBytes(path), path); }

}  // namespace fluorosim
