#pragma once
// Where a command's output goes, without ever replacing something the user named by something
// else (docs/reliability.md):
//  - "-": standard output, written directly;
//  - a FIFO, a character or block device: opened and written directly, streaming, never renamed;
//  - a symbolic link: resolved (a chain of links too), and its target written as below;
//  - a regular file or a new path: written to a temporary file beside it and renamed over it on
//    commit(), with the existing file's mode (and, where permitted, owner) kept; a new file gets
//    0666 less the umask. Without commit() (an error, an exception) the temporary file is removed,
//    and remove_temporaries_on_signals() removes it on SIGINT, SIGTERM and SIGHUP too.
//  - a write that fails (ENOSPC, EFBIG past the file size limit: SIGXFSZ is caught so the write
//    fails instead of the process dying) throws Error "PATH: write failed: ...".
// Contract: one Output per thread; throws Error naming the path on every failure.
#include <cstddef>
#include <string>
#include <string_view>

namespace posicast {

class Output {
 public:
  explicit Output(const std::string& path);
  ~Output();
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  void write(std::string_view bytes);  // buffered
  void commit();                       // flushes, and renames a temporary file into place
  const std::string& path() const noexcept { return path_; }
  bool direct() const noexcept { return tmp_.empty(); }  // stdout, a FIFO or a device

 private:
  void flush();
  std::string path_;    // as the user named it
  std::string target_;  // what is written: path_ with its links resolved
  std::string tmp_;     // the temporary file, if any
  int fd_ = -1;
  bool owns_fd_ = true;
  unsigned mode_ = 0;  // the mode the committed file gets
  int uid_ = -1, gid_ = -1;
  std::string buffer_;
  int slot_ = -1;  // in the signal handler's list of temporaries
};

// Throws ArgumentError naming out_option ("out": "--out PATH is the input file IN: ...") when out
// names the regular file that in names (links resolved: the same inode), so that no output ever
// replaces the input it is made from. "-", a new path, a FIFO or a device are never refused.
void refuse_output_over_input(const std::string& in, const std::string& out, const std::string& out_option);

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every Output's temporary file
// (async-signal-safe: unlink only) and exit with status 128 + the signal's number, and one for
// SIGXFSZ that returns, so that a write past the file size limit fails with EFBIG (an Error, and
// the temporary file removed as after any error).
void remove_temporaries_on_signals();

}  // namespace posicast
