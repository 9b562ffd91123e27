#include "tools/common/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

// ---- the temporary file a fatal signal must not leave behind ----

// Written before g_temp_armed is set and only read while it is: the signal
// handler may use nothing but these two and async-signal-safe calls.
char g_temp_path[4096];
volatile std::sig_atomic_t g_temp_armed = 0;

extern "C" void RemoveTempFileAndDie(int sig) {
  if (g_temp_armed != 0) ::unlink(g_temp_path);
  // SA_RESETHAND has restored the default action and the signal is blocked
  // while this runs: re-raised, it ends the program as it would have.
  ::raise(sig);
}

constexpr int kFatalSignals[] = {SIGINT, SIGTERM, SIGHUP};
constexpr std::size_t kFatalCount = sizeof kFatalSignals / sizeof kFatalSignals[0];

// While it lives: SIGXFSZ is ignored, so a write beyond the file size limit
// fails with EFBIG (which the writer reports and cleans up) instead of killing
// the program; SIGINT, SIGTERM and SIGHUP remove the temporary file first,
// unless the program had chosen to ignore or handle them itself.
class TempFileSignalGuard {
 public:
  explicit TempFileSignalGuard(const std::string& tmp) {
    if (tmp.size() < sizeof g_temp_path) {
      std::memcpy(g_temp_path, tmp.c_str(), tmp.size() + 1);
      g_temp_armed = 1;
    }
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGXFSZ, &ignore, &old_xfsz_);
    struct sigaction remove {};
    remove.sa_handler = RemoveTempFileAndDie;
    remove.sa_flags = static_cast<int>(SA_RESETHAND);  // the macro is unsigned; sa_flags is int
    sigemptyset(&remove.sa_mask);
    for (std::size_t i = 0; i < kFatalCount; ++i) {
      ::sigaction(kFatalSignals[i], nullptr, &old_[i]);
      installed_[i] = (old_[i].sa_flags & SA_SIGINFO) == 0 && old_[i].sa_handler == SIG_DFL;
      if (installed_[i]) ::sigaction(kFatalSignals[i], &remove, nullptr);
    }
  }
  ~TempFileSignalGuard() {
    for (std::size_t i = 0; i < kFatalCount; ++i) {
      if (installed_[i]) ::sigaction(kFatalSignals[i], &old_[i], nullptr);
    }
    ::sigaction(SIGXFSZ, &old_xfsz_, nullptr);
    g_temp_armed = 0;
  }
  TempFileSignalGuard(const TempFileSignalGuard&) = delete;
  TempFileSignalGuard& operator=(const TempFileSignalGuard&) = delete;

 private:
  struct sigaction old_xfsz_ {};
  struct sigaction old_[kFatalCount] {};
  bool installed_[kFatalCount] = {};
};

// Removes the temporary file on every way out but a successful rename.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  ~TempFile() {
    if (!committed_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  void Commit() { committed_ = true; }

 private:
  std::string path_;
  bool committed_ = false;
};

std::mutex g_write_mutex;
void (*g_before_rename_hook)() = nullptr;

std::string WriteErrorText(int err) {
  switch (err) {
    case EFBIG: return "file too large (the file size limit, ulimit -f, or the file system's maximum)";
    case ENOSPC: return "no space left on the device";
#ifdef EDQUOT
    case EDQUOT: return "disk quota exceeded";
#endif
    default: return std::strerror(err);
  }
}

// 0, or the errno of the first failure.
int WriteAll(int fd, const unsigned char* p, std::size_t n) {
  constexpr std::size_t kChunk = std::size_t{1} << 30;
  while (n > 0) {
    const ssize_t w = ::write(fd, p, std::min(n, kChunk));
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

int OpenExclusive(const std::string& tmp) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), kFlags, 0666);
  if (fd < 0 && errno == EEXIST) {
    // Left by an earlier run with the same process id that was killed
    // outright (SIGKILL): it is ours to replace.
    ::unlink(tmp.c_str());
    fd = ::open(tmp.c_str(), kFlags, 0666);
  }
  return fd;
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string ReadWholeFile(const std::string& path) {
  // Non-blocking so that opening a FIFO without a writer cannot hang; it is
  // refused below anyway.
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw ToolError(path, "", std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw ToolError(path, "", std::string("cannot stat: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ToolError(path, "", "is a directory; expected a file");
  if (!S_ISREG(st.st_mode)) {
    throw ToolError(path, "", "is not a regular file (a device, FIFO or socket); expected a file");
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(std::max<off_t>(st.st_size, 0)));
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd.get(), buf, sizeof buf);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw ToolError(path, "", std::string("read failed: ") + std::strerror(errno));
    }
    if (r == 0) break;
    bytes.append(buf, static_cast<std::size_t>(r));
  }
  return bytes;
}

}  // namespace

std::string ResolveOutputPath(const std::string& path) {
  constexpr int kMaxLinks = 40;  // as the kernel's ELOOP limit
  std::filesystem::path p = path;
  for (int i = 0; i < kMaxLinks; ++i) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p.string();
    char target[4096];
    const ssize_t n = ::readlink(p.c_str(), target, sizeof target - 1);
    if (n < 0) throw ToolError(path, "", std::string("cannot read the symbolic link: ") + std::strerror(errno));
    target[n] = '\0';
    const std::filesystem::path t = target;
    p = t.is_absolute() || p.parent_path().empty() ? t : p.parent_path() / t;
  }
  throw ToolError(path, "", "too many levels of symbolic links");
}

void WriteFileAtomically(const std::string& path, const void* data, std::size_t size) {
  const std::lock_guard<std::mutex> lock(g_write_mutex);
  // A link is written through (the link stays), like cp and compilers do;
  // the temporary file goes beside the target so the rename stays atomic.
  const std::string target = ResolveOutputPath(path);
  const std::string via = target == path ? "" : " (through the symbolic link to " + target + ")";
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw ToolError(path, "", "is a directory; expected the name of the file to write" + via);
  }
  const std::string tmp = target + ".tmp." + std::to_string(::getpid());
  const TempFileSignalGuard signals(tmp);
  TempFile temp(tmp);
  {
    const Fd fd(OpenExclusive(tmp));
    if (fd.get() < 0) throw ToolError(path, "", std::string("cannot create output: ") + std::strerror(errno) + via);
    int err = WriteAll(fd.get(), static_cast<const unsigned char*>(data), size);
    if (err == 0 && ::fsync(fd.get()) != 0) err = errno;
    if (err != 0) throw ToolError(path, "", "write failed: " + WriteErrorText(err) + "; no output written" + via);
  }
  if (g_before_rename_hook != nullptr) g_before_rename_hook();
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    throw ToolError(path, "", std::string("cannot rename temporary file into place: ") + std::strerror(errno) + via);
  }
  temp.Commit();
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, text.data(), text.size());
}

std::vector<std::uint8_t> ReadBinaryFile(const std::string& path) {
  const std::string bytes = ReadWholeFile(path);
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

std::string ReadTextFile(const std::string& path) { return ReadWholeFile(path); }

namespace detail {
void SetBeforeRenameHookForTest(void (*hook)()) { g_before_rename_hook = hook; }
}  // namespace detail

}  // namespace tools
