#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace handplan::io {

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

std::string write_text_file(const std::string& path, const std::string& text,
                            const std::vector<std::string>& protected_files) {
  for (const auto& input : protected_files) {
    if (!input.empty() && same_file(path, input)) return "'" + path + "' is an input of this run (" + input + ")";
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return "'" + path + "' is a directory";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == ENXIO) return "'" + path + "' is a FIFO with no reader";
    return "cannot open '" + path + "' (" + std::strerror(errno) + ")";
  }
  // Blocking writes from here on (a pipe with a slow reader is fine).
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      return "cannot write '" + path + "' (" + std::strerror(err) + ")";
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) return "cannot write '" + path + "' (" + std::strerror(errno) + ")";
  return std::string();
}

bool flush_stdout() {
  std::cout.flush();
  const bool ok = static_cast<bool>(std::cout);
  return std::fflush(stdout) == 0 && std::ferror(stdout) == 0 && ok;
}

}  // namespace handplan::io
