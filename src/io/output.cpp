#include "posicast/io/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
// The temporaries a signal handler removes: fixed slots, so the handler touches no allocator.
constexpr int kSlots = 16;
struct Slot {
  std::atomic<bool> used{false};   // claimed by an Output
  std::atomic<bool> ready{false};  // path holds its temporary's name
  char path[PATH_MAX] = {};
};
std::array<Slot, kSlots> g_slots;

int register_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    Slot& s = g_slots[static_cast<std::size_t>(i)];
    bool expected = false;
    if (s.used.compare_exchange_strong(expected, true)) {  // claim, fill, then publish
      std::memcpy(s.path, path.c_str(), path.size() + 1);
      s.ready.store(true);
      return i;
    }
  }
  return -1;  // more than kSlots outputs at once: this one is not cleaned up on a signal
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  Slot& s = g_slots[static_cast<std::size_t>(slot)];
  s.ready.store(false);
  s.used.store(false);
}

// SIGXFSZ (the file size limit, ulimit -f) caught and returned from: the write that passes the
// limit then fails with EFBIG, which ends the run as any write error does.
extern "C" void on_file_size_limit(int) {}

extern "C" void on_signal(int signo) {
  for (Slot& s : g_slots)
    if (s.ready.load()) ::unlink(s.path);
  ::_exit(128 + signo);
}

[[noreturn]] void fail(const std::string& path, const char* what) {
  const int e = errno;
  throw Error(
      fmt::format("{}: {}: {}{}", path, what, std::strerror(e), e == EFBIG ? " (the file size limit, ulimit -f)" : ""));
}

// The path a chain of symbolic links ends at (which need not exist yet).
std::string resolve_links(const std::string& path) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::vector<char> buf(PATH_MAX);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
    if (n < 0) fail(path, "cannot read the link");
    std::string link(buf.data(), static_cast<std::size_t>(n));
    if (link.empty() || link[0] != '/') {  // relative to the link's folder
      const std::size_t slash = p.rfind('/');
      link = (slash == std::string::npos ? std::string() : p.substr(0, slash + 1)) + link;
    }
    p = link;
  }
  errno = ELOOP;
  fail(path, "cannot resolve");
}
}  // namespace

Output::Output(const std::string& path) : path_(path) {
  if (path.empty()) throw Error("an output path must not be empty");
  buffer_.reserve(1 << 16);
  if (path == "-") {
    fd_ = STDOUT_FILENO;
    owns_fd_ = false;
    return;
  }
  target_ = resolve_links(path);
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw Error(fmt::format("{}: is a directory", path));
  if (exists && !S_ISREG(st.st_mode)) {  // a FIFO, a device, a socket: written as it is
    fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) fail(path, "cannot write");
    return;
  }
  if (exists) {
    mode_ = st.st_mode & 07777;
    uid_ = static_cast<int>(st.st_uid);
    gid_ = static_cast<int>(st.st_gid);
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode_ = 0666 & ~mask;
  }
  std::string name = target_ + ".tmpXXXXXX";
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) fail(path, "cannot write");
  tmp_ = name;
  slot_ = register_temporary(tmp_);
}

Output::~Output() {
  if (fd_ >= 0 && owns_fd_) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  unregister_temporary(slot_);
}

void Output::write(std::string_view bytes) {
  buffer_.append(bytes);
  if (buffer_.size() >= (1 << 16)) flush();
}

void Output::flush() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path_, "write failed");
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void Output::commit() {
  flush();
  if (tmp_.empty()) {  // written directly: nothing to rename
    if (owns_fd_ && ::close(fd_) != 0) fail(path_, "cannot write");
    fd_ = -1;
    return;
  }
  if (uid_ >= 0 && ::fchown(fd_, static_cast<uid_t>(uid_), static_cast<gid_t>(gid_)) != 0) {
    // Not permitted for another user's file: the file is then the writer's, as with any editor.
  }
  if (::fchmod(fd_, static_cast<mode_t>(mode_)) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    fail(path_, "cannot write");
  }
  fd_ = -1;
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) fail(path_, "cannot write");
  tmp_.clear();
  unregister_temporary(slot_);
  slot_ = -1;
}

void remove_temporaries_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &sa, nullptr);
  sa.sa_handler = on_file_size_limit;
  ::sigaction(SIGXFSZ, &sa, nullptr);
}

void refuse_output_over_input(const std::string& in, const std::string& out, const std::string& out_option) {
  if (in == "-" || out == "-") return;
  std::error_code error;
  if (!std::filesystem::is_regular_file(out, error) || !std::filesystem::equivalent(in, out, error) || error) return;
  throw ArgumentError(out_option, fmt::format(" {} is the input file {}: it would be replaced by the output made "
                                              "from it; name another file",
                                              out, in));
}

}  // namespace posicast
