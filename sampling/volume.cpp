#include "sampling/volume.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

#include "render/base/error.h"
#include "sampling/self_intersection.h"
#include "sampling/vec3_ops.h"

namespace fluorosim {

namespace {
// Every corner index names a vertex.
void requireValidIndices(const Mesh& mesh, const std::string& what) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (v >= mesh.vertices.size())
        throw Error(what + ": triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + " of " +
                    std::to_string(mesh.vertices.size()));
}

// TetGen's input: the mesh's points and one single-polygon facet per triangle.
void fillTetgenInput(const Mesh& mesh, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(mesh.vertices.size());
  in.pointlist = new REAL[3 * mesh.vertices.size()];
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int a = 0; a < 3; ++a) in.pointlist[3 * i + a] = mesh.vertices[i][a];
  in.numberoffacets = static_cast<int>(mesh.triangles.size());
  in.facetlist = new tetgenio::facet[mesh.triangles.size()];
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    tetgenio::facet& f = in.facetlist[t];
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) f.polygonlist[0].vertexlist[k] = static_cast<int>(mesh.triangles[t][k]);
  }
}

// TetGen runs in a forked child: it crashes (SIGSEGV in its memory pools, failed assertions) on many
// surfaces it cannot mesh, and its library mode throws an int from deep inside after freeing memory it
// does not own. The child only runs TetGen and writes the result to a pipe, then _exits (no exit
// handlers, no locks but malloc's, which glibc makes fork-safe; under ASan the child execs first, see
// FLUOROSIM_TETGEN_EXEC); the parent reads while the child writes, so outputs of any size stream through.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(std::array<uint32_t, 4>) == 16, "packed results");

struct ChildHeader {
  int32_t status = 0;  // 0: meshed; 1: TetGen threw an int (code); 2: out of memory; 3: threw something else
  int32_t code = 0;
  uint64_t points = 0, tets = 0;
};

bool writeAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<size_t>(w);
  }
  return true;
}

// Reads n bytes unless the writer ends first.
bool readAll(int fd, void* data, size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= static_cast<size_t>(r);
  }
  return true;
}

[[noreturn]] void childMain(int out, tetgenbehavior& b, tetgenio& in) {
  ChildHeader h;
  tetgenio* result = new tetgenio;  // never freed: the child _exits
  try {
    ::tetrahedralize(&b, &in, result);
  } catch (int code) {
    h.status = 1, h.code = code;
  } catch (const std::bad_alloc&) {
    h.status = 2;
  } catch (...) {
    h.status = 3;
  }
  if (h.status == 0) h.points = static_cast<uint64_t>(result->numberofpoints), h.tets = static_cast<uint64_t>(result->numberoftetrahedra);
  if (!writeAll(out, &h, sizeof h)) _exit(3);
  std::vector<double> buf;
  buf.reserve(8192);
  for (uint64_t i = 0; i < h.points; ++i) {
    buf.insert(buf.end(), result->pointlist + 3 * i, result->pointlist + 3 * i + 3);
    if (buf.size() >= 8190 || i + 1 == h.points) {
      if (!writeAll(out, buf.data(), buf.size() * sizeof(double))) _exit(3);
      buf.clear();
    }
  }
  std::vector<uint32_t> tets;
  tets.reserve(16384);
  for (uint64_t t = 0; t < h.tets; ++t) {
    for (int k = 0; k < 4; ++k)
      tets.push_back(static_cast<uint32_t>(result->tetrahedronlist[t * result->numberofcorners + k] - result->firstnumber));
    if (tets.size() >= 16380 || t + 1 == h.tets) {
      if (!writeAll(out, tets.data(), tets.size() * sizeof(uint32_t))) _exit(3);
      tets.clear();
    }
  }
  _exit(0);
}

// Closes a descriptor when it goes.
struct Fd {
  int fd = -1;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// Under AddressSanitizer the child execs this same program afresh before TetGen runs: GCC 12's ASan does not
// make its allocator fork-safe, so a child forked while another thread held an allocator lock hung in its first
// malloc (seen in the asan suite, `lesson --list`). The mesh and switches go to the new image in a memfd on fd 0;
// a constructor in it (below) sees FLUOROSIM_TETGEN_CHILD=1, runs childMain and _exits before main. Release
// builds fork only (glibc's malloc is fork-safe).
#if defined(__SANITIZE_ADDRESS__)
#define FLUOROSIM_TETGEN_EXEC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLUOROSIM_TETGEN_EXEC 1
#endif
#endif

#ifdef FLUOROSIM_TETGEN_EXEC
struct ExecInput {
  uint64_t vertices = 0, triangles = 0, switches = 0;
};

// Writes the mesh and switches for the exec'd child into fd (a memfd); false on a write error.
bool writeExecInput(int fd, const Mesh& mesh, const std::string& switches) {
  ExecInput h{mesh.vertices.size(), mesh.triangles.size(), switches.size()};
  static_assert(sizeof(mesh.triangles[0]) == 3 * sizeof(uint32_t), "packed triangles");
  return writeAll(fd, &h, sizeof h) && writeAll(fd, switches.data(), switches.size()) &&
         writeAll(fd, mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3)) &&
         writeAll(fd, mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
}

// The exec'd child's entry: reads fd 0 from its start and runs TetGen on it (status 5: unreadable input).
__attribute__((constructor)) void tetgenExecChild() {
  const char* flag = std::getenv("FLUOROSIM_TETGEN_CHILD");
  if (!flag || std::strcmp(flag, "1") != 0) return;
  ExecInput h;
  off_t at = 0;
  auto take = [&](void* data, size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      ssize_t r = ::pread(0, p, n, at);
      if (r <= 0) _exit(5);
      p += r, at += r, n -= static_cast<size_t>(r);
    }
  };
  take(&h, sizeof h);
  if (h.vertices > (1u << 30) || h.triangles > (1u << 30) || h.switches > 4096) _exit(5);
  std::string switches(h.switches, '\0');
  Mesh mesh;
  mesh.vertices.resize(h.vertices);
  mesh.triangles.resize(h.triangles);
  take(&switches[0], switches.size());
  take(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  take(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  tetgenio in;
  fillTetgenInput(mesh, in);
  tetgenbehavior b;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  if (!b.parse_commandline(sw.data())) _exit(5);
  childMain(3, b, in);
}
#endif

// The last non-empty line TetGen (or an assertion) printed, shortened, or "".
std::string lastLine(int fd) {
  off_t size = ::lseek(fd, 0, SEEK_END);
  if (size <= 0) return "";
  off_t from = size > 4096 ? size - 4096 : 0;
  std::string text(static_cast<size_t>(size - from), '\0');
  ssize_t r = ::pread(fd, &text[0], text.size(), from);
  text.resize(r > 0 ? static_cast<size_t>(r) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  std::string line = text.substr(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 32) c = ' ';
  return line.size() > 200 ? line.substr(0, 197) + "..." : line;
}

// Why the child ended without a mesh, for "<what>: tetrahedralization failed: <why>".
std::string childFailure(int status, const ChildHeader& h, bool gotHeader, const std::string& said) {
  std::string why;
  if (gotHeader && h.status == 1) {
    const int code = h.code;
    why = code == 1    ? "out of memory"
          : code == 3  ? "the surface intersects itself"
          : code == 4  ? "the surface has a feature too small for TetGen's tolerance"
          : code == 5  ? "two surface facets are too close"
          : code == 10 ? "TetGen rejected the input surface"
                       : "TetGen failed";
    return why + " (TetGen code " + std::to_string(code) + ")";
  }
  if (gotHeader && h.status == 2) return "out of memory";
  if (WIFSIGNALED(status))
    why = "TetGen crashed (signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
          "); the surface most likely has nearly coincident or crossing facets";
  else if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    why = "TetGen's process exited with status " + std::to_string(WEXITSTATUS(status));
  else
    why = "TetGen's process ended without a result";
  return said.empty() ? why : why + " (it printed: " + said + ")";
}

// Runs ::tetrahedralize(b, in) in a child process; any failure of it is an Error naming what.
TetMesh tetgenInChild(tetgenbehavior& b, tetgenio& in, const Mesh& mesh, const std::string& switches,
                      const std::string& what, bool quiet) {
  const std::string failed = what + ": tetrahedralization failed: ";
  Fd rd, wr, log, input;
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) throw Error(failed + "cannot make a pipe (" + std::strerror(errno) + ")");
  rd.fd = p[0], wr.fd = p[1];
  log.fd = ::memfd_create("tetgen-output", MFD_CLOEXEC);
  if (log.fd < 0) throw Error(failed + "cannot make a log file (" + std::strerror(errno) + ")");
#ifdef FLUOROSIM_TETGEN_EXEC
  input.fd = ::memfd_create("tetgen-input", MFD_CLOEXEC);
  if (input.fd < 0 || !writeExecInput(input.fd, mesh, switches))
    throw Error(failed + "cannot write TetGen's input (" + std::strerror(errno) + ")");
  std::vector<char*> env;  // made before the fork: the child must not allocate
  static char childFlag[] = "FLUOROSIM_TETGEN_CHILD=1";
  for (char** e = environ; *e; ++e) env.push_back(*e);
  env.push_back(childFlag);
  env.push_back(nullptr);
  static char childName[] = "fluorosim-tetgen";
  char* argv[] = {childName, nullptr};
  (void)b, (void)in;  // the exec'd child builds its own from the mesh
#else
  (void)mesh, (void)switches;
#endif
  std::fflush(nullptr);  // nothing buffered is written twice
  pid_t pid = ::fork();
  if (pid < 0) throw Error(failed + "cannot start a process (" + std::strerror(errno) + ")");
  if (pid == 0) {
    int w = ::fcntl(wr.fd, F_DUPFD, 100), l = ::fcntl(log.fd, F_DUPFD, 100);
    if (w < 0 || l < 0 || ::dup2(l, 1) < 0 || ::dup2(l, 2) < 0 || ::dup2(w, 3) < 0) _exit(4);
#ifdef FLUOROSIM_TETGEN_EXEC
    if (::dup2(input.fd, 0) < 0) _exit(4);
#endif
    ::close_range(4, ~0u, 0);  // no other pipe's write end stays open here
    ::signal(SIGPIPE, SIG_DFL);
#ifdef FLUOROSIM_TETGEN_EXEC
    ::execve("/proc/self/exe", argv, env.data());
    _exit(4);
#else
    childMain(3, b, in);
#endif
  }
  wr.reset();
  ChildHeader h;
  TetMesh tm;
  bool gotHeader = readAll(rd.fd, &h, sizeof h), complete = false;
  if (gotHeader && h.status == 0 && h.points < (1ull << 31) && h.tets < (1ull << 31)) {
    tm.vertices.resize(h.points);
    tm.tets.resize(h.tets);
    complete = readAll(rd.fd, tm.vertices.data(), h.points * sizeof(Vec3)) &&
               readAll(rd.fd, tm.tets.data(), h.tets * sizeof(tm.tets[0]));
  }
  rd.reset();  // a child still writing gets SIGPIPE
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (complete && clean) {
    for (const auto& t : tm.tets)
      for (uint32_t v : t)
        if (v >= tm.vertices.size()) throw Error(failed + "TetGen returned a tetrahedron with a bad corner");
    if (!quiet) {
      std::string all(static_cast<size_t>(std::max<off_t>(0, ::lseek(log.fd, 0, SEEK_END))), '\0');
      if (!all.empty() && ::pread(log.fd, &all[0], all.size(), 0) > 0) std::fwrite(all.data(), 1, all.size(), stdout);
    }
    return tm;
  }
  throw Error(failed + childFailure(status, h, gotHeader, lastLine(log.fd)));
}
}  // namespace

void requireClosedManifold(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) throw Error(what + ": the mesh has no triangles");
  EdgeReport e = analyzeEdges(mesh);
  if (e.closedManifold()) return;
  throw Error(what + ": the mesh is not closed and manifold (" + std::to_string(e.boundaryEdges) +
              " boundary edges used by one triangle, " + std::to_string(e.nonManifoldEdges) +
              " non-manifold edges used by more than two, of " + std::to_string(e.edges) +
              " edges); volume labeling needs a watertight surface");
}

TetMesh tetrahedralize(const Mesh& mesh, const std::string& what, const std::string& switches) {
  requireValidIndices(mesh, what);
  requireNoSelfIntersection(mesh, what);
  return runTetgen(mesh, what, switches);
}

TetMesh runTetgen(const Mesh& mesh, const std::string& what, const std::string& switches) {
  requireValidIndices(mesh, what);
  tetgenio in;
  fillTetgenInput(mesh, in);
  tetgenbehavior b;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  if (!b.parse_commandline(sw.data())) throw Error(what + ": bad TetGen switches '" + switches + "'");
  TetMesh tm = tetgenInChild(b, in, mesh, switches, what, switches.find('Q') != std::string::npos);
  if (tm.tets.empty()) throw Error(what + ": tetrahedralization produced no tetrahedra (no enclosed volume)");
  return tm;
}

double tetVolume(const TetMesh& tm, size_t t) {
  const auto& q = tm.tets[t];
  Vec3 a = v3::sub(tm.vertices[q[1]], tm.vertices[q[0]]), b = v3::sub(tm.vertices[q[2]], tm.vertices[q[0]]),
       c = v3::sub(tm.vertices[q[3]], tm.vertices[q[0]]);
  return std::fabs(v3::dot(a, v3::cross(b, c))) / 6.0;
}

double totalVolume(const TetMesh& tm) {
  double v = 0;
  for (size_t t = 0; t < tm.tets.size(); ++t) v += tetVolume(tm, t);
  return v;
}

}  // namespace fluorosim
