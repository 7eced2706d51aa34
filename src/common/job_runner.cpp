#include "energy_dwa_local_planner/common/job_runner.hpp"

#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

namespace edwa {
namespace {

// The pipe carries frames: one tag byte, the payload's length (8 bytes, host order), the payload.
constexpr char kProgress = 'P', kPart = 'R', kError = 'E', kDone = 'D';
constexpr std::size_t kHeader = 1 + sizeof(std::uint64_t);

// Writes all of `data`; false when the pipe is gone (the parent ended).
bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t w = ::write(fd, data, size);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w, size -= static_cast<std::size_t>(w);
  }
  return true;
}

bool sendFrame(int fd, char tag, const std::string& payload) {
  char header[kHeader];
  header[0] = tag;
  const std::uint64_t size = payload.size();
  std::memcpy(header + 1, &size, sizeof size);
  return writeAll(fd, header, kHeader) && writeAll(fd, payload.data(), payload.size());
}

struct Child {
  std::size_t k = 0;
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;  // received, not yet parsed
  std::vector<std::string> parts;
  std::string error;
  bool done = false;
};

// Parses the complete frames at the front of c.buffer; progress lines go to `progress` at once.
void parseFrames(Child& c, const std::function<void(std::size_t, const std::string&)>& progress) {
  std::size_t at = 0;
  while (c.buffer.size() - at >= kHeader) {
    std::uint64_t size = 0;
    std::memcpy(&size, c.buffer.data() + at + 1, sizeof size);
    if (c.buffer.size() - at - kHeader < size) break;
    const char tag = c.buffer[at];
    std::string payload = c.buffer.substr(at + kHeader, size);
    at += kHeader + size;
    if (tag == kProgress) progress(c.k, payload);
    else if (tag == kPart) c.parts.push_back(std::move(payload));
    else if (tag == kError) c.error = "threw: " + payload;
    else if (tag == kDone) c.done = true;
  }
  c.buffer.erase(0, at);
}

JobOutcome outcomeOf(Child& c, int status) {
  JobOutcome out;
  if (WIFSIGNALED(status)) {
    out.signal = WTERMSIG(status);
    out.error = "killed by signal " + std::to_string(out.signal) + " (" + strsignal(out.signal) + ")";
  } else if (WIFEXITED(status)) {
    out.exit_status = WEXITSTATUS(status);
    if (!c.error.empty()) out.error = c.error;
    else if (out.exit_status != 0) out.error = "exited with status " + std::to_string(out.exit_status);
    else if (!c.done) out.error = "exited before sending its result";
  } else {
    out.error = "ended with wait status " + std::to_string(status);
  }
  if (!c.buffer.empty() && out.error.empty()) out.error = "sent an incomplete result";
  out.ok = out.error.empty();
  if (out.ok) out.parts = std::move(c.parts);
  return out;
}

pid_t waitChild(pid_t pid, int* status) {
  for (;;) {
    const pid_t r = ::waitpid(pid, status, 0);
    if (r >= 0 || errno != EINTR) return r;
  }
}

// Ends the children still running (an error in the parent): no orphan goes on computing.
void endChildren(std::vector<Child>& active) {
  for (Child& c : active) {
    ::kill(c.pid, SIGKILL);
    int status = 0;
    waitChild(c.pid, &status);
    ::close(c.fd);
  }
  active.clear();
}

[[noreturn]] void runChild(std::size_t k, const Job& job, int fd) {
  int code = 0;
  try {
    const JobContext ctx(fd);
    const std::vector<std::string> parts = job(k, ctx);
    bool sent = true;
    for (const std::string& p : parts) sent = sent && sendFrame(fd, kPart, p);
    if (!sent || !sendFrame(fd, kDone, "")) code = 3;
  } catch (const std::exception& err) {
    sendFrame(fd, kError, err.what());
    code = 1;
  } catch (...) {
    sendFrame(fd, kError, "an exception that is not a std::exception");
    code = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);  // not exit(): the caller's atexit handlers and static destructors are the parent's
}

}  // namespace

void JobContext::progress(const std::string& line) const { sendFrame(fd_, kProgress, line); }

int defaultJobCount() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void runJobs(std::size_t n, const Job& job, const std::function<void(std::size_t, JobOutcome&)>& on_result,
             const JobRunnerOptions& options) {
  const std::size_t limit = static_cast<std::size_t>(options.jobs > 0 ? options.jobs : defaultJobCount());
  const auto progress = options.on_progress ? options.on_progress : [&options](std::size_t k, const std::string& line) {
    const std::string text = (options.label ? options.label(k) : std::string()) + line + "\n";
    std::fputs(text.c_str(), stderr);
  };
  std::vector<Child> active;
  std::map<std::size_t, JobOutcome> finished;  // ended, waiting for the jobs before them
  std::size_t next = 0, reported = 0;
  try {
    while (reported < n) {
      while (active.size() < limit && next < n) {
        int fds[2];
        if (::pipe(fds) != 0) throw std::runtime_error(std::string("runJobs: pipe: ") + std::strerror(errno));
        std::fflush(nullptr);  // else the child would repeat what the parent's buffers hold
        const pid_t pid = ::fork();
        if (pid < 0) {
          ::close(fds[0]), ::close(fds[1]);
          throw std::runtime_error(std::string("runJobs: fork: ") + std::strerror(errno));
        }
        if (pid == 0) {
          ::close(fds[0]);
          for (const Child& c : active) ::close(c.fd);
          runChild(next, job, fds[1]);
        }
        ::close(fds[1]);
        Child c;
        c.k = next++, c.pid = pid, c.fd = fds[0];
        active.push_back(std::move(c));
      }
      std::vector<pollfd> polled;
      for (const Child& c : active) polled.push_back({c.fd, POLLIN, 0});
      if (!polled.empty() && ::poll(polled.data(), polled.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("runJobs: poll: ") + std::strerror(errno));
      }
      for (std::size_t i = polled.size(); i-- > 0;) {
        if (polled[i].revents == 0) continue;
        Child& c = active[i];
        char chunk[65536];
        const ssize_t r = ::read(c.fd, chunk, sizeof chunk);
        if (r < 0 && errno == EINTR) continue;
        if (r > 0) {
          c.buffer.append(chunk, static_cast<std::size_t>(r));
          parseFrames(c, progress);
          continue;
        }
        // End of the pipe (or an error reading it): the child has exited or is about to.
        ::close(c.fd);
        int status = 0;
        if (waitChild(c.pid, &status) < 0) status = 0x7f00;  // cannot happen for our own child; a failure then
        finished.emplace(c.k, outcomeOf(c, status));
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(i));
      }
      for (auto it = finished.find(reported); it != finished.end(); it = finished.find(reported)) {
        on_result(reported, it->second);
        finished.erase(it);
        ++reported;
      }
    }
  } catch (...) {
    endChildren(active);
    throw;
  }
}

std::string machineDescription() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      cpu = line.substr(line.find(':') + 1);
      cpu.erase(0, cpu.find_first_not_of(" \t"));
      break;
    }
  double load[3] = {0, 0, 0};
  char text[64] = "unknown";
  if (getloadavg(load, 3) > 0) std::snprintf(text, sizeof text, "%.2f", load[0]);
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, load average " + text +
         " (1 min)";
}

}  // namespace edwa
