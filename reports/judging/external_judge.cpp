#include "reports/judging/external_judge.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "engine/io/json_text.h"
#include "engine/io/text_excerpt.h"

namespace atlas {
namespace {

// The first line of `text`, cut to 200 printable characters, for a message.
std::string excerpt(const std::string& text) {
  const std::string s = text.substr(0, text.find('\n'));
  return s.empty() ? "(nothing)" : quoted_excerpt(s, 200);
}

struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (::pipe2(fd, O_CLOEXEC) != 0) throw JudgeFailure(std::string("cannot make a pipe: ") + std::strerror(errno));
  }
  ~Pipe() {
    for (int f : fd)
      if (f >= 0) ::close(f);
  }
  void close_end(int k) {
    if (fd[k] >= 0) ::close(fd[k]);
    fd[k] = -1;
  }
};

// The verdicts of a judge's stdout: JSON lines, or one JSON array of them.
std::map<std::string, std::string> parse_verdicts(const std::string& out, const std::vector<std::string>& criteria) {
  std::vector<nlohmann::json> items;
  const nlohmann::json whole = nlohmann::json::parse(out, nullptr, false);
  if (!whole.is_discarded() && whole.is_array()) {
    items.assign(whole.begin(), whole.end());
  } else {
    std::stringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded()) throw JudgeFailure("malformed output: not JSON: " + excerpt(line));
      items.push_back(j);
    }
  }
  const std::set<std::string> wanted(criteria.begin(), criteria.end());
  std::map<std::string, std::string> verdicts;
  for (const nlohmann::json& j : items) {
    if (!j.is_object() || !j.contains("criterion") || !j["criterion"].is_string() || !j.contains("winner") ||
        !j["winner"].is_string())
      throw JudgeFailure("malformed output: a verdict needs string \"criterion\" and \"winner\": " +
                         excerpt(json_text(j, -1)));
    const std::string c = j["criterion"], w = j["winner"];
    if (!wanted.count(c)) throw JudgeFailure("malformed output: criterion '" + c + "' was not asked");
    if (w != "left" && w != "right" && w != "tie")
      throw JudgeFailure("malformed output: winner '" + w + "' for " + c + " is none of left, right, tie");
    if (!verdicts.emplace(c, w).second) throw JudgeFailure("malformed output: two verdicts for " + c);
  }
  for (const std::string& c : criteria)
    if (!verdicts.count(c)) throw JudgeFailure("malformed output: no verdict for " + c);
  return verdicts;
}

}  // namespace

std::map<std::string, std::string> ask_external_judge(const std::string& command, const std::string& input,
                                                      const std::vector<std::string>& criteria,
                                                      double timeout_seconds) {
  Pipe in, out, err;
  const pid_t pid = ::fork();
  if (pid < 0) throw JudgeFailure(std::string("cannot start the judge: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::dup2(in.fd[0], 0);
    ::dup2(out.fd[1], 1);
    ::dup2(err.fd[1], 2);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  in.close_end(0);
  out.close_end(1);
  err.close_end(1);
  ::fcntl(in.fd[1], F_SETFL, O_NONBLOCK);
  std::string stdout_text, stderr_text;
  size_t written = 0;
  if (input.empty()) in.close_end(1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  bool timed_out = false;
  while (out.fd[0] >= 0 || err.fd[0] >= 0) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd fds[3];
    int n = 0;
    for (int f : {out.fd[0], err.fd[0]}) fds[n++] = {f, POLLIN, 0};
    if (in.fd[1] >= 0) fds[n++] = {in.fd[1], POLLOUT, 0};
    if (::poll(fds, nfds_t(n), int(std::min<long long>(left.count(), 1000))) < 0 && errno != EINTR) break;
    for (int k = 0; k < n; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      if (fds[k].fd == in.fd[1]) {
        const ssize_t w = ::write(in.fd[1], input.data() + written, input.size() - written);
        if (w > 0) written += size_t(w);
        if (w < 0 && errno != EAGAIN && errno != EINTR) in.close_end(1);  // the judge closed its stdin: fine
        if (written == input.size()) in.close_end(1);
        continue;
      }
      char buffer[4096];
      const ssize_t r = ::read(fds[k].fd, buffer, sizeof buffer);
      if (r > 0) {
        (fds[k].fd == out.fd[0] ? stdout_text : stderr_text).append(buffer, size_t(r));
        if (stdout_text.size() > (16u << 20)) throw JudgeFailure("malformed output: more than 16 MB");
      } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
        if (fds[k].fd == out.fd[0])
          out.close_end(0);
        else
          err.close_end(0);
      }
    }
  }
  int status = 0;
  if (timed_out) {
    ::kill(-pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    throw JudgeFailure("timeout: no answer within " + std::to_string(int(timeout_seconds)) + " s (killed)");
  }
  // Output closed: wait for the exit, still within the deadline.
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      throw JudgeFailure("timeout: the judge closed its output but did not exit within " +
                         std::to_string(int(timeout_seconds)) + " s (killed)");
    }
    ::usleep(2000);
  }
  ::kill(-pid, SIGKILL);  // leftovers of the judge's group
  if (WIFSIGNALED(status))
    throw JudgeFailure("the judge was killed by signal " + std::to_string(WTERMSIG(status)) + "; stderr " +
                       excerpt(stderr_text));
  if (WEXITSTATUS(status) != 0)
    throw JudgeFailure("the judge exited with status " + std::to_string(WEXITSTATUS(status)) + "; stderr " +
                       excerpt(stderr_text));
  return parse_verdicts(stdout_text, criteria);
}

}  // namespace atlas
