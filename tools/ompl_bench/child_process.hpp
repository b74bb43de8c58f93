// Running a job in a child process of its own (fork) and reading its answer
// back through a pipe. Why: OMPL 1.5 takes its global seed once per process
// (ompl::RNG::setSeed must come before any RNG exists), so every (planner,
// seed) of OMPL's gets a fresh process; and a run that crashes or hangs cannot
// take the benchmark down with it.
#pragma once

#include <functional>
#include <string>

namespace handplan::ompl_bench {

struct ChildResult {
  bool ok = false;       // the child exited 0 and sent an answer
  std::string answer;    // what the job returned
  std::string error;     // why not ok: "killed by signal 11", "timed out after 30 s", ...
};

// Forks; the child runs `job` and writes its return value to a pipe, then
// _exit()s (no atexit handlers, no stdio buffers flushed twice: the parent's
// std::cout and std::cerr are flushed before the fork). An exception thrown by
// the job is reported as its error. The parent waits at most `timeout_s`
// seconds for the answer, then kills that child (by its pid) and reports a
// time-out.
ChildResult run_in_child(const std::function<std::string()>& job, double timeout_s);

}  // namespace handplan::ompl_bench
