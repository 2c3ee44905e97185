#include "core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace lg {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw input_file_error(path + ": " + reason);
}

std::string errno_text(int err) {
  switch (err) {
    case ENOENT: return "no such file";
    case ELOOP: return "too many levels of symbolic links (a symlink loop?)";
    case ENOTDIR: return "a component of the path is not a directory";
    case EACCES: return "permission denied";
    case ENAMETOOLONG: return "the path is too long";
    default: return std::strerror(err);
  }
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct fd_guard {
  int fd;
  ~fd_guard() {
    if (fd >= 0) ::close(fd);
  }
};

void check_stat(const std::string& path, const struct stat& st, uint64_t max_bytes,
                const std::string& what) {
  if (!S_ISREG(st.st_mode)) fail(path, std::string("is not a regular file (") + kind_of(st.st_mode) + ")");
  if (uint64_t(st.st_size) > max_bytes)
    fail(path, "is " + std::to_string(uint64_t(st.st_size)) + " bytes (" +
                   byte_size_text(uint64_t(st.st_size)) + "); " + what + " may be at most " +
                   byte_size_text(max_bytes));
}

}  // namespace

std::string byte_size_text(uint64_t bytes) {
  // Limits are powers of two and print exactly; sizes of files print in decimal units.
  static const char* binary[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  for (int k = 4; k >= 1; --k) {
    const uint64_t unit = 1ull << (10 * k);
    if (bytes >= unit && bytes % unit == 0) return std::to_string(bytes / unit) + " " + binary[k];
  }
  static const char* decimal[] = {"bytes", "kB", "MB", "GB", "TB"};
  double v = double(bytes);
  int k = 0;
  while (v >= 1000.0 && k < 4) v /= 1000.0, ++k;
  if (k == 0) return std::to_string(bytes) + " bytes";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %s", v, decimal[k]);
  return b;
}

std::string read_input_file(const std::string& path, uint64_t max_bytes, const std::string& what) {
  // stat first: opening a FIFO (even to look at it) could block, and a device has no size.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) fail(path, errno_text(errno));
  check_stat(path, st, max_bytes, what);
  // Non-blocking and checked again through the descriptor: the path may have been replaced by
  // a FIFO or a bigger file between the stat and the open.
  fd_guard f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) fail(path, "cannot open: " + errno_text(errno));
  if (::fstat(f.fd, &st) != 0) fail(path, "cannot stat: " + errno_text(errno));
  check_stat(path, st, max_bytes, what);
  // At most max_bytes + 1 bytes: a file growing while read is refused, not followed.
  std::string data;
  data.resize(size_t(st.st_size) + 1);
  size_t got = 0;
  for (;;) {
    if (got == data.size()) {
      if (got > max_bytes) break;
      data.resize(size_t(std::min<uint64_t>(max_bytes + 1, uint64_t(data.size()) * 2)));
    }
    const ssize_t n = ::read(f.fd, data.data() + got, data.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, "read failed: " + errno_text(errno));
    if (n == 0) break;
    got += size_t(n);
  }
  if (got > max_bytes)
    fail(path, "grew while being read beyond the limit: " + what + " may be at most " +
                   byte_size_text(max_bytes));
  data.resize(got);
  return data;
}

}  // namespace lg
