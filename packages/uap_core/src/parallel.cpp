// Fork-based parallel map: workers write their lines to a temporary folder, progress on a pipe.
#include "uap_core/parallel.hpp"

#include "uap_core/atomic_file.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace uap::core {

std::vector<std::string> run_workers(int jobs, const std::function<std::string(int, const std::function<void()>&)>& work,
                                     const std::function<void(int)>& progress, const std::string& what) {
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("uap_par_" + std::to_string(::getpid()) + "_" +
                    std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::filesystem::create_directories(tmp);
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error(what + ": pipe() failed");
  std::cout.flush();
  std::cerr.flush();
  std::vector<pid_t> kids;
  for (int j = 0; j < jobs; ++j) {
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(what + ": fork() failed");
    if (pid == 0) {
      ::close(fd[0]);
      int rc = 0;
      try {
        const std::function<void()> tick = [&] {
          const char b = 1;
          if (::write(fd[1], &b, 1) != 1) rc = 3;
        };
        write_file_atomically(tmp / ("part_" + std::to_string(j)), work(j, tick));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "\n%s: worker %d: %s\n", what.c_str(), j, e.what());
        rc = 4;
      }
      ::close(fd[1]);
      ::_exit(rc);
    }
    kids.push_back(pid);
  }
  ::close(fd[1]);
  int done = 0;
  progress(0);
  char buf[256];
  for (;;) {
    const ssize_t n = ::read(fd[0], buf, sizeof buf);
    if (n > 0) {
      done += static_cast<int>(n);
      progress(done);
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fd[0]);
  bool ok = true;
  for (const pid_t p : kids) {
    int st = 0;
    ::waitpid(p, &st, 0);
    ok = ok && WIFEXITED(st) && WEXITSTATUS(st) == 0;
  }
  std::vector<std::string> out;
  if (ok) {
    for (int j = 0; j < jobs; ++j) {
      std::ifstream in(tmp / ("part_" + std::to_string(j)), std::ios::binary);
      out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  if (!ok) throw std::runtime_error(what + ": a worker process failed");
  return out;
}

std::vector<std::string> parallel_map(int total, int jobs, const std::function<std::string(int)>& fn,
                                      const std::function<void(int)>& progress) {
  std::vector<std::string> out(static_cast<std::size_t>(total));
  jobs = std::max(1, std::min(jobs, total));
  if (jobs == 1) {
    progress(0);
    for (int i = 0; i < total; ++i) {
      out[static_cast<std::size_t>(i)] = fn(i);
      progress(i + 1);
    }
    return out;
  }
  const auto parts = run_workers(
      jobs,
      [&](int j, const std::function<void()>& tick) {
        std::ostringstream lines;
        for (int i = j; i < total; i += jobs) {
          lines << i << '\t' << fn(i) << '\n';
          tick();
        }
        return lines.str();
      },
      progress, "parallel_map");
  for (const std::string& part : parts) {
    std::istringstream in(part);
    for (std::string line; std::getline(in, line);) {
      const auto tab = line.find('\t');
      if (tab == std::string::npos) continue;
      out[static_cast<std::size_t>(std::stoi(line.substr(0, tab)))] = line.substr(tab + 1);
    }
  }
  return out;
}

}  // namespace uap::core
