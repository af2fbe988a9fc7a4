#include "render/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "render/base/error.h"

namespace fluorosim {

namespace {
// Temporary files in flight, for the signal handler (fixed slots: no allocation there).
constexpr int kSlots = 16;
char gTemp[kSlots][4096];
std::atomic<bool> gUsed[kSlots];
std::mutex gMutex;

void onSignal(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (gUsed[i].load()) unlink(gTemp[i]);
  signal(sig, SIG_DFL);
  raise(sig);
}

int claim(const std::string& p) {
  std::lock_guard<std::mutex> lock(gMutex);
  for (int i = 0; i < kSlots; ++i)
    if (!gUsed[i].load() && p.size() < sizeof(gTemp[i])) {
      std::strcpy(gTemp[i], p.c_str());
      gUsed[i].store(true);
      return i;
    }
  return -1;
}

void release(int slot) {
  if (slot >= 0) gUsed[slot].store(false);
}

std::string dirOf(const std::string& path) {
  auto s = path.find_last_of('/');
  return s == std::string::npos ? "." : (s == 0 ? "/" : path.substr(0, s));
}

std::string baseOf(const std::string& path) {
  auto s = path.find_last_of('/');
  return s == std::string::npos ? path : path.substr(s + 1);
}
}  // namespace

void installInterruptCleanup() {
  static bool done = false;
  if (done) return;
  done = true;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  // Renaming over a device, pipe or folder would replace it (as root, /dev/null itself): refuse.
  struct stat st;
  if (stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    fail(path, "", "exists and is not a regular file; choose a file path for the output");
  std::string tmpl = dirOf(path) + "/." + baseOf(path) + ".tmp.XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  int fd = mkstemp(buf.data());
  if (fd < 0) fail(path, "", std::string("cannot create a file in this folder (") + std::strerror(errno) + ")");
  fchmod(fd, 0644);
  close(fd);
  std::string tmp(buf.data());
  int slot = claim(tmp);
  try {
    write(tmp);
    // Test hook: simulate an interruption in the middle of a write.
    if (const char* e = std::getenv("FLUOROSIM_TEST_INTERRUPT_WRITE"); e && *e == '1') raise(SIGTERM);
    int f = open(tmp.c_str(), O_RDONLY);
    if (f >= 0) { fsync(f); close(f); }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      fail(path, "", std::string("cannot move the finished file into place (") + std::strerror(errno) + ")");
  } catch (...) {
    unlink(tmp.c_str());
    release(slot);
    throw;
  }
  release(slot);
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  writeAtomically(path, [&](const std::string& tmp) {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail(path, "", std::string("cannot open for writing (") + std::strerror(errno) + ")");
    size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    bool ok = n == bytes.size() && std::fflush(f) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) fail(path, "", std::string("write failed (") + std::strerror(errno) + ")");
  });
}

}  // namespace fluorosim
