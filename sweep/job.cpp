#include "sweep/job.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "scene/load_scene.hpp"
#include "sweep/scene_hash.hpp"

extern char** environ;

namespace millsim::sweep {
namespace fs = std::filesystem;

std::string run_stem(std::int64_t run) {
  char b[32];
  std::snprintf(b, sizeof b, "runs/r%06lld", static_cast<long long>(run));
  return b;
}

std::string self_exe() { return fs::read_symlink("/proc/self/exe").string(); }

nlohmann::json to_json(const JobSpec& j) {
  nlohmann::json m = {{"body", j.measure.body}, {"target", j.measure.target}};
  if (j.measure.from) m["from"] = *j.measure.from;
  if (j.measure.to) m["to"] = *j.measure.to;
  return {{"run", j.run}, {"dir", j.dir}, {"scene", j.scene}, {"overrides", j.overrides},
          {"measure", m}, {"keep", static_cast<int>(j.keep)}};
}

JobSpec job_from_json(const nlohmann::json& j) {
  JobSpec s;
  s.run = j.at("run").get<std::int64_t>();
  s.dir = j.at("dir").get<std::string>();
  s.scene = j.at("scene").get<std::string>();
  s.overrides = j.at("overrides").get<std::vector<std::string>>();
  const auto& m = j.at("measure");
  s.measure.body = m.at("body").get<std::string>();
  s.measure.target = m.at("target").get<std::string>();
  if (m.contains("from")) s.measure.from = m["from"].get<double>();
  if (m.contains("to")) s.measure.to = m["to"].get<double>();
  s.keep = static_cast<Keep>(j.at("keep").get<int>());
  return s;
}

nlohmann::json to_json(const JobResult& r) {
  return {{"run", r.run}, {"status", r.status}, {"error", r.error}, {"scene_hash", r.scene_hash},
          {"worker", r.worker}, {"wall_s", r.wall_s}, {"measure", r.measure}};
}

JobResult result_from_json(const nlohmann::json& j) {
  JobResult r;
  r.run = j.at("run").get<std::int64_t>();
  r.status = j.at("status").get<std::string>();
  r.error = j.at("error").get<std::string>();
  r.scene_hash = j.at("scene_hash").get<std::string>();
  r.worker = j.at("worker").get<std::string>();
  r.wall_s = j.at("wall_s").get<double>();
  r.measure = j.at("measure");
  return r;
}

namespace {

bool launcher_variable(const char* e) {
  // A child that saw these would take itself for an MPI rank.
  return std::strncmp(e, "OMPI_", 5) == 0 || std::strncmp(e, "PMIX_", 5) == 0 || std::strncmp(e, "PMI_", 4) == 0;
}

// fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a child outlives no
// sweep (a killed sweep must not leave a run writing into its directory).
pid_t spawn(const std::vector<std::string>& args, const std::string& cwd, const std::string& log, bool append) {
  std::vector<std::string> env_store;
  for (char** e = environ; *e; ++e)
    if (!launcher_variable(*e)) env_store.emplace_back(*e);
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);
  // The running image, even when a rebuild has replaced the file since the sweep started:
  // a sweep's runs all come from one binary.
  const std::string exe = "/proc/self/exe";
  const int fd = ::open((fs::path(cwd) / log).c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd < 0) throw std::runtime_error(cwd + "/" + log + ": cannot write");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    if (::chdir(cwd.c_str()) != 0) ::_exit(127);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    ::execve(exe.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(fd);
  return pid;
}

// The child's exit status; forwards a stop as SIGINT so the run removes its temporary.
int wait_child(pid_t pid, const std::atomic<bool>* stop) {
  bool sent = false;
  while (true) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      return 1;
    }
    if (r < 0 && errno != EINTR) return 1;
    if (stop && stop->load() && !sent) {
      ::kill(pid, SIGINT);
      sent = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// The child's own error line ("millsim: error: ..."), else its last line.
std::string error_line(const std::string& log_path, int rc) {
  std::ifstream in(log_path);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("millsim: error: ", 0) == 0) error = line.substr(16);
  }
  std::string e = !error.empty() ? error : !last.empty() ? last : "no output";
  return e + " (exit " + std::to_string(rc) + ")";
}

void write_result(const std::string& dir, const JobResult& r) {
  const fs::path path = fs::path(dir) / (run_stem(r.run) + ".json");
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << to_json(r).dump() << "\n";
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

nlohmann::json read_result_file(const std::string& dir, std::int64_t run) {
  std::ifstream in(fs::path(dir) / (run_stem(run) + ".json"));
  if (!in) return nullptr;
  try {
    nlohmann::json j;
    in >> j;
    return j.contains("status") ? j : nlohmann::json();
  } catch (const std::exception&) {
    return nullptr;  // a complete file always parses; anything else is rerun
  }
}

JobResult execute(const JobSpec& job, const std::string& worker, const std::atomic<bool>* stop) {
  const double t0 = now_s();
  JobResult r;
  r.run = job.run;
  r.worker = worker;
  const std::string stem = run_stem(job.run);
  const fs::path dir(job.dir);
  // An earlier attempt's leftovers (a killed sweep, --retry-failed) must not be read as this one's.
  std::error_code ec;
  for (const char* ext : {".json", ".h5", ".xmf", ".measure.json", ".log"}) fs::remove(dir / (stem + ext), ec);
  // Only this job writes this run's files (the session holds the directory's lock), so
  // a temporary left here is a killed attempt's, whatever its pid says now.
  const std::string tmp_prefix = fs::path(stem).filename().string() + ".h5.tmp-";
  for (fs::directory_iterator it(dir / "runs", ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind(tmp_prefix, 0) == 0) fs::remove(it->path(), ec);
  auto finish = [&](std::string status, std::string error) {
    r.status = std::move(status);
    r.error = std::move(error);
    r.wall_s = now_s() - t0;
    if (r.status != "interrupted") write_result(job.dir, r);
    return r;
  };
  try {
    r.scene_hash = fnv1a_hex(load_scene(job.scene, job.overrides).resolved_scene);
  } catch (const InputError& e) {
    return finish("failed", e.what());
  }
  const std::string exe = self_exe(), log = stem + ".log";
  std::vector<std::string> run = {exe, "run", job.scene, "--out", stem + ".h5", "--quiet"};
  for (const auto& o : job.overrides) run.insert(run.end(), {"--set", o});
  int rc = wait_child(spawn(run, job.dir, log, false), stop);
  if (rc == 130 || (stop && stop->load())) return finish("interrupted", "");
  if (rc != 0) return finish("failed", error_line((dir / log).string(), rc));

  std::vector<std::string> measure = {exe, "measure", stem + ".h5", "--json", stem + ".measure.json"};
  if (!job.measure.body.empty()) measure.insert(measure.end(), {"--body", job.measure.body});
  char b[40];
  if (job.measure.from) {
    std::snprintf(b, sizeof b, "%.17g", *job.measure.from);
    measure.insert(measure.end(), {"--from", b});
  }
  if (job.measure.to) {
    std::snprintf(b, sizeof b, "%.17g", *job.measure.to);
    measure.insert(measure.end(), {"--to", b});
  }
  rc = wait_child(spawn(measure, job.dir, log, true), stop);
  if (rc == 130 || (stop && stop->load())) return finish("interrupted", "");
  if (rc != 0) return finish("failed", "measure: " + error_line((dir / log).string(), rc));
  {
    std::ifstream in(dir / (stem + ".measure.json"));
    r.measure = nlohmann::json::parse(in);
  }
  fs::remove(dir / (stem + ".measure.json"), ec);
  if (job.keep == Keep::None) {
    fs::remove(dir / (stem + ".h5"), ec);
    fs::remove(dir / (stem + ".xmf"), ec);
  }
  return finish("done", "");
}

}  // namespace millsim::sweep
