// SPDX-License-Identifier: GPL-3.0-or-later
// Throughput of batch reprocessing: sessions per minute of `phenoarm-cli process --jobs J --db`
// against the number of jobs J, with the trait database written in the same run.
//
// usage: bench-batch-throughput [N] [max_jobs]
// Simulates N sessions (default 200, V2..V5 by seed) once into a temporary folder, then for
// J = 1, 2, 4, ... up to max_jobs (default 4) runs the built phenoarm-cli next to this
// program as a child process on all of them, each run into a new database, and prints wall
// time, sessions per minute, speed-up over one job and the database's session count. The
// figure is the real command's: start-up, reading, the pipeline, results/ and the database.
// Exits 1 when a run fails or its database does not hold exactly N sessions.
// The development machine has 2 cores, so J = 4 shows the cost of oversubscription rather
// than more speed-up; the database is written by one thread at a time (see command_process.cpp).
// The cores are shared with other work, so the program ends by printing the load average and
// the parallelism a plain CPU-bound loop gets at that moment: read the speed-up against it.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/progress.h"
#include "core/trait_store.h"
#include "devices/sim/session_simulator.h"

namespace {

using namespace phenoarm;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage = "usage: bench-batch-throughput [N sessions, default 200] [max_jobs, default 4]\n";

/// A positive whole number from `text`, or nothing.
std::optional<int> positive(const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 1 || value > 100000) return std::nullopt;
  return static_cast<int>(value);
}

/// Removes the temporary folder however the program leaves main.
struct TempFolder {
  fs::path path;
  ~TempFolder() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

/// Runs `argv` with stdout and stderr into `log`; the child's exit code, or -1 when it could
/// not be started or did not exit normally.
int runLogged(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> raw;
  for (const std::string& a : argv) raw.push_back(const_cast<char*>(a.c_str()));
  raw.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(raw[0], raw.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

/// The last `lines` lines of the file at `path`, on stderr (a failed run's own messages).
void printTail(const fs::path& path, std::size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  for (const std::string& line : tail) std::cerr << "  " << line << "\n";
}

/// The 1-minute load average: other programs sharing the cores make J > 1 gain less.
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one_minute;
  in >> one_minute;
  return one_minute.empty() ? "unknown" : one_minute;
}

/// Wall seconds for `threads` threads each doing the same fixed arithmetic. The ratio of one
/// thread's time to two threads' doing twice the work is the parallelism the machine grants
/// us now: near 2 on two idle cores, near 1 when other programs take the rest (the kernel's
/// autogroup shares the CPU between sessions, not threads).
double spinSeconds(int threads) {
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([] {
      volatile std::uint64_t x = 1;
      for (std::uint64_t i = 0; i < 400'000'000ULL; ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    });
  }
  for (std::thread& t : pool) t.join();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 3) {
    std::cerr << kUsage;
    return 2;
  }
  const std::optional<int> sessions = argc > 1 ? positive(argv[1]) : 200;
  const std::optional<int> max_jobs = argc > 2 ? positive(argv[2]) : 4;
  if (!sessions || !max_jobs || *max_jobs > 256) {
    std::cerr << "bench-batch-throughput: N and max_jobs must be whole numbers >= 1 (max_jobs <= 256)\n"
              << kUsage;
    return 2;
  }

  // The command under test is the one built with this program, in the same bin/ folder.
  std::error_code ec;
  const fs::path cli = fs::canonical("/proc/self/exe", ec).parent_path() / "phenoarm-cli";
  if (ec || !fs::exists(cli)) {
    std::cerr << "bench-batch-throughput: no phenoarm-cli next to this program (" << cli.string()
              << "); build it: cmake --build BUILD_DIR --target phenoarm-cli\n";
    return 1;
  }

  std::string pattern = (fs::temp_directory_path() / "phenoarm-bench-batch-XXXXXX").string();
  if (!mkdtemp(pattern.data())) {
    std::cerr << "bench-batch-throughput: could not create a temporary folder under "
              << fs::temp_directory_path().string() << "\n";
    return 1;
  }
  TempFolder tmp{pattern};
  const fs::path sessions_dir = tmp.path / "sessions";
  fs::create_directories(sessions_dir);

  // Simulated once; every run reprocesses the same folders (overwriting their results/).
  const auto sim_start = Clock::now();
  core::NullProgress quiet;
  for (int i = 0; i < *sessions; ++i) {
    devices::sim::SimulatedSessionParams params;
    const auto seed = static_cast<std::uint64_t>(1 + i);
    params.plant.stage = devices::sim::growthStageForSeed(seed);
    auto dir = devices::sim::simulateSession(params, seed, sessions_dir, "2026-12-14T10:00:00Z", quiet);
    if (!dir) {
      std::cerr << "bench-batch-throughput: simulating plant " << seed << ": " << dir.error().message << "\n";
      return 1;
    }
  }
  const double sim_s = std::chrono::duration<double>(Clock::now() - sim_start).count();
  std::printf("%d simulated sessions (V2..V5) in %.1f s; command: %s process --jobs J --db DB SESSIONS\n\n",
              *sessions, sim_s, cli.string().c_str());

  std::vector<int> job_counts;
  for (int j = 1; j <= *max_jobs; j *= 2) job_counts.push_back(j);
  if (job_counts.back() != *max_jobs) job_counts.push_back(*max_jobs);

  const std::string load_before = loadAverage();
  std::printf("| jobs | wall s | sessions/min | speed-up | sessions in db |\n");
  std::printf("|---|---|---|---|---|\n");
  double one_job_s = 0;
  bool ok = true;
  for (int jobs : job_counts) {
    const fs::path db = tmp.path / ("traits_j" + std::to_string(jobs) + ".sqlite");
    const fs::path log = tmp.path / ("process_j" + std::to_string(jobs) + ".log");
    const auto start = Clock::now();
    const int code = runLogged({cli.string(), "process", "--jobs", std::to_string(jobs), "--db", db.string(),
                                sessions_dir.string()},
                               log);
    const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (jobs == 1) one_job_s = wall_s;

    // Counted through a store of our own after the command exited: what it left in the file.
    long long stored = -1;
    if (auto store = core::TraitStore::open(db)) {
      if (auto count = store->sessionCount()) stored = *count;
    }
    std::printf("| %d | %.2f | %.0f | %.2f | %lld |\n", jobs, wall_s, 60.0 * *sessions / wall_s,
                one_job_s / wall_s, stored);
    std::fflush(stdout);
    if (code != 0) {
      std::cerr << "bench-batch-throughput: process --jobs " << jobs << " exited " << code
                << "; its output follows\n";
      printTail(log, 20);
      ok = false;
    }
    if (stored != *sessions) {
      std::cerr << "bench-batch-throughput: --jobs " << jobs << " left " << stored << " sessions in the database, expected "
                << *sessions << "\n";
      ok = false;
    }
  }
  std::printf("\n%u hardware threads; 1-minute load average before the runs %s, after %s\n",
              std::thread::hardware_concurrency(), load_before.c_str(), loadAverage().c_str());
  const double one = spinSeconds(1);
  const double two = spinSeconds(2);
  std::printf("parallelism available now (a CPU-bound loop, 2 x the work on 2 threads vs 1): %.2f\n",
              2.0 * one / two);
  return ok ? 0 : 1;
}
