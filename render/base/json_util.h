#pragma once
// Reading JSON user files with errors that name the file and the key path
// ("scene.json: specimens[2].labeling.density_per_um2: expected a number, got \"high\"").
#include <array>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fluorosim {

using Json = nlohmann::json;

// A JSON value together with the file it came from and its key path.
class JsonNode {
 public:
  JsonNode(const Json& value, std::string file, std::string path) : v_(&value), file_(std::move(file)), path_(std::move(path)) {}
  const Json& value() const { return *v_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool has(const char* key) const { return v_->is_object() && v_->contains(key); }
  // The child at key (must exist) or index.
  JsonNode operator[](const char* key) const;
  JsonNode operator[](size_t index) const;
  size_t size() const { return v_->size(); }

  // Errors for this node's location.
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void expected(const std::string& what) const;

  // Requires an object whose keys are all in allowed; otherwise names the unknown key.
  void requireObject(std::initializer_list<const char*> allowed) const;
  void requireArray() const;

  double number() const;
  double positive() const;     // > 0
  double nonNegative() const;  // >= 0
  long long integer() const;
  bool boolean() const;
  std::string string() const;
  std::string oneOf(std::initializer_list<const char*> choices) const;
  std::vector<double> numbers(size_t count) const;  // count 0: any length >= 1
  std::array<double, 3> vec3() const;

  // Optional children with defaults.
  double number(const char* key, double def) const { return has(key) ? (*this)[key].number() : def; }
  double positive(const char* key, double def) const { return has(key) ? (*this)[key].positive() : def; }
  bool boolean(const char* key, bool def) const { return has(key) ? (*this)[key].boolean() : def; }
  long long integer(const char* key, long long def) const { return has(key) ? (*this)[key].integer() : def; }
  std::string string(const char* key, const std::string& def) const { return has(key) ? (*this)[key].string() : def; }

 private:
  const Json* v_;
  std::string file_, path_;
};

// Short description of a JSON value for messages: a number, "text", an object...
std::string describeJson(const Json& v);

// Parses JSON text; syntax errors name the file, line and column.
Json parseJsonText(const std::string& text, const std::string& file);

// Reads and parses a JSON file (errors name the file).
Json readJsonFile(const std::string& path);

// A numeric scene key path ("specimens[1].position_um[0]", "camera.background_photons"): the number there, or an
// Error naming the file and the path when it is absent or not a number.
double jsonPathNumber(const Json& doc, const std::string& path, const std::string& file);
// Sets the number at an existing key path (the same errors).
void setJsonPathNumber(Json& doc, const std::string& path, double value, const std::string& file);

// Reads a whole file as bytes; throws naming the file if it cannot be read.
std::string readFileBytes(const std::string& path);

}  // namespace fluorosim
