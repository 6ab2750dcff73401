// Atomic output files: mkstemp beside the target, write, fsync, chmod 0644, rename.
#include "uap_core/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace uap::core {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int err) {
  throw std::runtime_error(file.string() + ": " + what + (err != 0 ? std::string(": ") + std::strerror(err) : ""));
}

/// Creates the temporary file; returns its descriptor and fills `tmp`.
int make_temporary(const std::filesystem::path& file, std::string& tmp) {
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  tmp = dir.string();
  tmp += "/.";
  tmp += file.filename().string();
  tmp += ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(file, "cannot create a temporary file in '" + dir.string() + "'", errno);
  return fd;
}

void commit(const std::filesystem::path& file, const std::string& tmp) {
  // mkstemp creates 0600; outputs are ordinary data files.
  if (::chmod(tmp.c_str(), 0644) != 0 || std::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "cannot move the temporary file into place", err);
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, std::string_view content) {
  std::string tmp;
  const int fd = make_temporary(file, tmp);
  const auto abandon = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(file, what, err);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("cannot flush");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "cannot close", err);
  }
  commit(file, tmp);
}

void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(const std::filesystem::path& tmp)>& write) {
  std::string tmp;
  ::close(make_temporary(file, tmp));
  try {
    write(tmp);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  commit(file, tmp);
}

}  // namespace uap::core
