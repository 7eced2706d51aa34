// runJobs: the benchmarks' independent runs (mission_bench's variants × repetitions, load_worth's
// cases) in up to J child processes at once (issue 15, item 4). Job k runs in its own fork()ed
// child, which sends its progress lines and its result (text parts, e.g. a rendered JSON record)
// back through a pipe; the parent prints the progress lines as they arrive and hands the results
// over in job order, k = 0, 1, ..., so a tool's output is the same whatever J is. A child that
// throws, exits or dies by a signal is that job's failure (with the exception's message, the exit
// status or the signal), the other jobs still run, and the parent never waits on a dead child.
//
// Children are fork()s of the caller: they start with its state (configuration loaded, ODE
// initialised or not), so call runJobs before any thread of the caller's starts (a forked child
// holds only the forking thread). A child writes nothing to the caller's files; what it returns
// is written by the parent.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace edwa {

// What a running job sees: where its progress lines go (to the parent, which prints them).
class JobContext {
 public:
  explicit JobContext(int fd) : fd_(fd) {}
  // One progress line (no trailing newline needed): printed by the parent as it arrives.
  void progress(const std::string& line) const;

 private:
  int fd_;
};

struct JobOutcome {
  bool ok = false;
  std::vector<std::string> parts;  // the job's result when ok, as it returned them
  std::string error;               // why not: "threw: <message>", "exited with status N", "killed by signal S (name)"
  int exit_status = 0;             // the child's exit status (when it exited)
  int signal = 0;                  // the signal that ended it (0: none)
};

struct JobRunnerOptions {
  int jobs = 0;  // at most this many children at once; 0: std::thread::hardware_concurrency()
  // A progress line of job k; default: `label(k)` (when set) then the line, to stderr.
  std::function<void(std::size_t, const std::string&)> on_progress;
  std::function<std::string(std::size_t)> label;  // the default on_progress's prefix per job
};

using Job = std::function<std::vector<std::string>(std::size_t k, const JobContext& ctx)>;

// Runs job(k) for k = 0 .. n-1 as described above and calls on_result(k, outcome) in order of k as
// soon as job k and every job before it have ended. Throws std::runtime_error when a pipe or a
// child cannot be made (after ending the children it started); an exception from on_result ends
// the running children too and is passed on.
void runJobs(std::size_t n, const Job& job, const std::function<void(std::size_t, JobOutcome&)>& on_result,
             const JobRunnerOptions& options = {});

// The -j default: std::thread::hardware_concurrency(), at least 1.
int defaultJobCount();

// "<CPU model>, N hardware threads, load average A (1 min)": the machine a benchmark ran on, for
// its report's header (the load: the machine may be shared).
std::string machineDescription();

}  // namespace edwa
