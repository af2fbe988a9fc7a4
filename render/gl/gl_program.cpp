// GLSL compile/link with file:line errors, and GL error checks.
#include "render/gl/gl_program.h"

#include <cctype>
#include <sstream>

#include "render/base/error.h"

namespace fluorosim {

namespace {

// File n of a shader starts with "#line n·kLineBase+1 n": drivers that ignore #line's
// source-string number (Mesa reports 0) still report a line that names the file.
constexpr unsigned long kLineBase = 100000;

// Rewrites a driver log's "N:LINE(COL)" (Mesa), "N(LINE)" (NVIDIA) or "N:LINE:" (AMD) at the
// start of a message to "FILE:LINE".
std::string translateLog(const std::string& log, const std::vector<std::string>& names) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    size_t p = 0;
    if (line.compare(0, 7, "ERROR: ") == 0 || line.compare(0, 9, "WARNING: ") == 0) p = line.find(' ') + 1;
    size_t a = p;
    while (a < line.size() && std::isdigit(static_cast<unsigned char>(line[a]))) ++a;
    if (a > p && a < line.size() && (line[a] == ':' || line[a] == '(')) {
      size_t b = a + 1, c = b;
      while (c < line.size() && std::isdigit(static_cast<unsigned char>(line[c]))) ++c;
      if (c > b) {
        size_t n = std::stoul(line.substr(p, a - p));
        unsigned long at = std::stoul(line.substr(b, c - b));
        if (at >= kLineBase) n = at / kLineBase;
        std::string file = n < names.size() ? names[n] : "source " + std::to_string(n);
        size_t rest = c;
        if (rest < line.size() && line[rest] == ')') ++rest;
        if (rest < line.size() && line[rest] == '(') rest = line.find(')', rest) + 1;  // column
        while (rest < line.size() && (line[rest] == ':' || line[rest] == ' ')) ++rest;
        line = line.substr(0, p) + file + ":" + std::to_string(at % kLineBase) + ": " + line.substr(rest);
      }
    }
    if (!out.empty()) out += " | ";
    out += line;
  }
  return out;
}

std::string stageName(GLenum stage) {
  switch (stage) {
    case GL_VERTEX_SHADER: return "vertex shader";
    case GL_FRAGMENT_SHADER: return "fragment shader";
    case GL_COMPUTE_SHADER: return "compute shader";
    default: return "shader";
  }
}

}  // namespace

GLuint compileShaderSources(GLenum stage, const std::vector<std::pair<std::string, std::string>>& namedSources) {
  // Source string 0 is the version line; file n (from 1) starts with a #line naming it.
  std::vector<std::string> names{"<version>"};
  std::vector<std::string> texts{"#version 430 core\n"};
  for (const auto& ns : namedSources) {
    names.push_back(ns.first);
    size_t n = names.size() - 1;
    texts.push_back("#line " + std::to_string(n * kLineBase + 1) + " " + std::to_string(n) + "\n" + ns.second + "\n");
  }
  std::vector<const GLchar*> ptrs;
  for (const auto& t : texts) ptrs.push_back(t.c_str());
  GLuint shader = glCreateShader(stage);
  if (!shader) throw Error("gl: glCreateShader failed for " + names.back());
  glShaderSource(shader, static_cast<GLsizei>(ptrs.size()), ptrs.data(), nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE, length = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, &log[0]);
    glDeleteShader(shader);
    throw Error("gl: compiling " + stageName(stage) + " " + names.back() + ": " +
                translateLog(log.c_str(), names));
  }
  return shader;
}

GLuint compileShaderFiles(GLenum stage, const std::vector<std::string>& files) {
  std::vector<std::pair<std::string, std::string>> sources;
  for (const auto& f : files) {
    auto it = embeddedShaders().find(f);
    if (it == embeddedShaders().end()) throw Error("gl: shader file " + f + " is not embedded in this build");
    sources.emplace_back("shaders/" + f, it->second);
  }
  return compileShaderSources(stage, sources);
}

GLuint linkProgram(const std::vector<GLuint>& shaders, const std::string& label) {
  GLuint program = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(program, s);
  glLinkProgram(program);
  for (GLuint s : shaders) {
    glDetachShader(program, s);
    glDeleteShader(s);
  }
  GLint ok = GL_FALSE, length = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, &log[0]);
    glDeleteProgram(program);
    throw Error("gl: linking " + label + ": " + translateLog(log.c_str(), {}));
  }
  return program;
}

void checkGlError(const char* stage) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  std::string name;
  switch (e) {
    case GL_INVALID_ENUM: name = "GL_INVALID_ENUM"; break;
    case GL_INVALID_VALUE: name = "GL_INVALID_VALUE"; break;
    case GL_INVALID_OPERATION: name = "GL_INVALID_OPERATION"; break;
    case GL_INVALID_FRAMEBUFFER_OPERATION: name = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
    case GL_OUT_OF_MEMORY: name = "GL_OUT_OF_MEMORY"; break;
    default: name = "GL error " + std::to_string(e);
  }
  while (glGetError() != GL_NO_ERROR) {
  }
  throw Error(std::string("gl: ") + stage + ": " + name);
}

}  // namespace fluorosim
