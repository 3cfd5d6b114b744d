#pragma once
// What several tests share: the source and binary folders, scratch directories, and child
// processes started (and always stopped) by PID.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace ihu::testing {

// How much longer a test's bounded waits may be: IHU_TEST_TIME_SCALE (default 1), which a
// sanitizer's build sets (bench/sanitizers.sh: its processes run several times slower).
inline double time_scale() {
  const char* v = std::getenv("IHU_TEST_TIME_SCALE");
  const double scale = v ? std::atof(v) : 1.0;
  return scale >= 1.0 ? scale : 1.0;
}
inline std::chrono::milliseconds scaled(std::chrono::milliseconds timeout) {
  return std::chrono::milliseconds(
      static_cast<long long>(static_cast<double>(timeout.count()) * time_scale()));
}

inline std::filesystem::path source_dir() {
  const char* d = std::getenv("IHU_SOURCE_DIR");
  return d ? d : std::filesystem::current_path();
}

inline std::filesystem::path bin_dir() {
  const char* d = std::getenv("IHU_BIN_DIR");
  return d ? d : std::filesystem::current_path() / "build" / "bin";
}

// A launcher of the project by name (launch_scripts/NAME).
inline std::string script(const std::string& name) { return (source_dir() / "launch_scripts" / name).string(); }

// The value of `key` in a one-line JSON object (an `evaluate` result), as written and without
// its quotes; "" when the key is absent.
inline std::string json_field(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\":\"?([^,\"}]*)"))) return "";
  return m[1].str();
}

// A fresh directory under /tmp, removed with the object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& stem) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  // IHU_KEEP_SCRATCH=1 keeps the directory (logs of a failed run) and says where it is
  ~ScratchDir() {
    if (std::getenv("IHU_KEEP_SCRATCH") != nullptr) {
      std::cerr << "kept " << path_.string() << std::endl;
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A DDS domain of this test run's own, so concurrent runs never meet.
inline int private_domain() { return 100 + static_cast<int>(::getpid() % 100); }

// Waits (up to `timeout`) until a society started by society.sh with --run-dir RUN says its
// bridge heard all `ihus` IHUs (RUN/bridge_s0.log); returns whether it did.
inline bool wait_for_society(const std::filesystem::path& run_dir, int ihus,
                             std::chrono::milliseconds timeout = std::chrono::milliseconds(30000)) {
  const std::string up = "all " + std::to_string(ihus) + " IHUs up";
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream log(run_dir / "bridge_s0.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (text.find(up) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// A child process with stdout and stderr in `log`; stopped (TERM, then KILL) by PID.
// `own_process_group`: it leads a process group of its own, as a shell's foreground job, so
// that a Ctrl-C can be sent to it and everything it started (kill(-pid, SIGINT)).
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log,
        const std::vector<std::string>& extra_env = {}, bool own_process_group = false) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e) env_text.emplace_back(*e);
    for (const auto& e : extra_env) env_text.push_back(e);
    std::vector<char*> env;
    for (auto& e : env_text) env.push_back(e.data());
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    if (own_process_group) {
      posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
      posix_spawnattr_setpgroup(&attributes, 0);
    }
    if (posix_spawn(&pid_, args[0], &actions, &attributes, args.data(), env.data()) != 0) pid_ = -1;
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0 || exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  // Waits up to `timeout` for the child to end; returns its exit code (or -signal), or -1000.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) return -1000;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return exit_code();
  }
  int exit_code() const {
    if (pid_ <= 0) return 127;  // never started (no such program): as a shell says it
    if (WIFEXITED(status_)) return WEXITSTATUS(status_);
    if (WIFSIGNALED(status_)) return -WTERMSIG(status_);
    return -1;
  }
  int stop() {
    if (!running()) return exit_code();
    ::kill(pid_, SIGTERM);
    if (wait(std::chrono::milliseconds(5000)) == -1000) {
      ::kill(pid_, SIGKILL);
      wait(std::chrono::milliseconds(5000));
      // a KILLed participant leaves its shared-memory files behind
      if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
        // nothing to clean, or fastdds-tools missing: neither fails a test
      }
    }
    return exit_code();
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

// Runs a command to completion (bounded by `timeout`); returns the exit code, output in `out`.
inline int run_command(const std::vector<std::string>& argv, std::string& out,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(120000),
                       const std::vector<std::string>& extra_env = {}) {
  ScratchDir dir("ihu_cmd");
  const auto log = dir / "out.log";
  int code;
  {
    Child child(argv, log, extra_env);
    code = child.wait(scaled(timeout));
    if (code == -1000) child.stop();
  }
  out = read_text(log);
  return code;
}

}  // namespace ihu::testing
