// runJobs (common/job_runner.hpp): results in job order whatever finishes first, a crashing job
// reported with its signal or status while the others complete, the same outcomes with one child
// at a time as with three, never more children than asked, big results through the pipe.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "energy_dwa_local_planner/common/job_runner.hpp"

namespace edwa {
namespace {

struct Collected {
  std::vector<std::size_t> order;                        // k as on_result saw them
  std::vector<JobOutcome> outcomes;                      // in that order
  std::map<std::size_t, std::vector<std::string>> lines;  // progress lines per job
};

Collected collect(std::size_t n, const Job& job, int jobs) {
  Collected c;
  JobRunnerOptions opt;
  opt.jobs = jobs;
  opt.on_progress = [&](std::size_t k, const std::string& line) { c.lines[k].push_back(line); };
  runJobs(n, job, [&](std::size_t k, JobOutcome& r) { c.order.push_back(k), c.outcomes.push_back(r); }, opt);
  return c;
}

double nowS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Job k: two progress lines, then sleeps so that the later jobs end first, returns two parts.
std::vector<std::string> sleepyJob(std::size_t k, const JobContext& ctx, std::size_t n) {
  ctx.progress("job " + std::to_string(k) + " starts");
  std::this_thread::sleep_for(std::chrono::milliseconds(40 * static_cast<int>(n - k)));
  ctx.progress("job " + std::to_string(k) + " ends");
  return {"result " + std::to_string(k), std::string(k, 'x')};
}

TEST(JobRunner, ResultsComeInJobOrderWhenLaterJobsEndFirst) {
  const std::size_t n = 6;
  const Collected c = collect(n, [&](std::size_t k, const JobContext& ctx) { return sleepyJob(k, ctx, n); }, 3);
  ASSERT_EQ(c.order.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(c.order[k], k);
    ASSERT_TRUE(c.outcomes[k].ok) << c.outcomes[k].error;
    ASSERT_EQ(c.outcomes[k].parts.size(), 2u);
    EXPECT_EQ(c.outcomes[k].parts[0], "result " + std::to_string(k));
    EXPECT_EQ(c.outcomes[k].parts[1], std::string(k, 'x'));
    EXPECT_EQ(c.lines.at(k), (std::vector<std::string>{"job " + std::to_string(k) + " starts", "job " + std::to_string(k) + " ends"}));
  }
}

Job crashingJobs() {
  return [](std::size_t k, const JobContext& ctx) -> std::vector<std::string> {
    ctx.progress("job " + std::to_string(k));
    if (k == 1) ::raise(SIGSEGV);
    if (k == 2) std::abort();
    if (k == 3) ::_exit(7);
    if (k == 4) throw std::runtime_error("no such section");
    if (k == 5) return {};  // no parts is a result too
    return {"done " + std::to_string(k)};
  };
}

TEST(JobRunner, ACrashingJobIsReportedWithItsStatusAndTheOthersStillRun) {
  const Collected c = collect(8, crashingJobs(), 3);
  ASSERT_EQ(c.outcomes.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(c.order[k], k);
  EXPECT_FALSE(c.outcomes[1].ok);
  EXPECT_EQ(c.outcomes[1].signal, SIGSEGV);
  EXPECT_NE(c.outcomes[1].error.find("killed by signal " + std::to_string(SIGSEGV)), std::string::npos) << c.outcomes[1].error;
  EXPECT_FALSE(c.outcomes[2].ok);
  EXPECT_EQ(c.outcomes[2].signal, SIGABRT);
  EXPECT_FALSE(c.outcomes[3].ok);
  EXPECT_EQ(c.outcomes[3].signal, 0);
  EXPECT_EQ(c.outcomes[3].exit_status, 7);
  EXPECT_EQ(c.outcomes[3].error, "exited with status 7");
  EXPECT_FALSE(c.outcomes[4].ok);
  EXPECT_EQ(c.outcomes[4].error, "threw: no such section");
  EXPECT_EQ(c.outcomes[4].exit_status, 1);
  EXPECT_TRUE(c.outcomes[5].ok) << c.outcomes[5].error;
  EXPECT_TRUE(c.outcomes[5].parts.empty());
  for (const std::size_t k : {0u, 6u, 7u}) {
    ASSERT_TRUE(c.outcomes[k].ok) << k << ": " << c.outcomes[k].error;
    EXPECT_EQ(c.outcomes[k].parts, std::vector<std::string>{"done " + std::to_string(k)});
  }
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(c.lines.at(k), std::vector<std::string>{"job " + std::to_string(k)}) << k;
}

TEST(JobRunner, OneChildAtATimeGivesWhatThreeGive) {
  const std::size_t n = 8;
  const Job sleepy = [&](std::size_t k, const JobContext& ctx) { return sleepyJob(k, ctx, n); };
  for (const Job& job : {sleepy, crashingJobs()}) {
    const Collected one = collect(n, job, 1), three = collect(n, job, 3);
    ASSERT_EQ(one.order, three.order);
    ASSERT_EQ(one.outcomes.size(), three.outcomes.size());
    for (std::size_t k = 0; k < one.outcomes.size(); ++k) {
      EXPECT_EQ(one.outcomes[k].ok, three.outcomes[k].ok) << k;
      EXPECT_EQ(one.outcomes[k].parts, three.outcomes[k].parts) << k;
      EXPECT_EQ(one.outcomes[k].error, three.outcomes[k].error) << k;
      EXPECT_EQ(one.outcomes[k].exit_status, three.outcomes[k].exit_status) << k;
      EXPECT_EQ(one.outcomes[k].signal, three.outcomes[k].signal) << k;
    }
    EXPECT_EQ(one.lines, three.lines);
  }
}

TEST(JobRunner, NeverMoreChildrenThanAskedAndThoseRunTogether) {
  // Each job reports when it ran; with -j 2 at most two intervals overlap, and two do (the jobs
  // sleep 300 ms, far longer than starting a child takes).
  const auto spans = [](int jobs) {
    std::vector<std::pair<double, double>> out;
    runJobs(6, [](std::size_t, const JobContext&) -> std::vector<std::string> {
      const double t0 = nowS();
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      return {std::to_string(t0), std::to_string(nowS())};
    }, [&](std::size_t, JobOutcome& r) {
      ASSERT_TRUE(r.ok) << r.error;
      out.emplace_back(std::stod(r.parts[0]), std::stod(r.parts[1]));
    }, JobRunnerOptions{jobs, {}, {}});
    return out;
  };
  for (const int jobs : {1, 2}) {
    const auto s = spans(jobs);
    ASSERT_EQ(s.size(), 6u);
    int most = 0;
    for (const auto& a : s) {  // jobs running at a's start
      int running = 0;
      for (const auto& b : s) running += b.first <= a.first && a.first < b.second;
      most = std::max(most, running);
    }
    EXPECT_EQ(most, jobs);
  }
}

TEST(JobRunner, ResultsOfMegabytesFromSeveralChildrenAtOnce) {
  // Bigger than a pipe's buffer: the parent must read every child while they write.
  const Collected c = collect(4, [](std::size_t k, const JobContext& ctx) -> std::vector<std::string> {
    for (int i = 0; i < 1000; ++i) ctx.progress("line " + std::to_string(i));
    return {std::string(3'000'000 + k, static_cast<char>('a' + k)), "tail"};
  }, 3);
  ASSERT_EQ(c.outcomes.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(c.outcomes[k].ok) << c.outcomes[k].error;
    EXPECT_EQ(c.outcomes[k].parts[0], std::string(3'000'000 + k, static_cast<char>('a' + k)));
    EXPECT_EQ(c.outcomes[k].parts[1], "tail");
    ASSERT_EQ(c.lines.at(k).size(), 1000u);
    EXPECT_EQ(c.lines.at(k).back(), "line 999");
  }
}

TEST(JobRunner, AnErrorInTheCallerEndsTheRunningChildren) {
  // on_result throws at job 0: the call returns with that exception at once instead of waiting
  // for the other (hour-long) children, which are ended.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(runJobs(3, [](std::size_t k, const JobContext&) -> std::vector<std::string> {
    if (k > 0) std::this_thread::sleep_for(std::chrono::hours(1));
    return {};
  }, [](std::size_t, JobOutcome&) { throw std::runtime_error("disk full"); }, JobRunnerOptions{3, {}, {}}),
               std::runtime_error);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

TEST(JobRunner, NoJobsAndTheDefaults) {
  int calls = 0;
  runJobs(0, [](std::size_t, const JobContext&) { return std::vector<std::string>{}; },
          [&](std::size_t, JobOutcome&) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_GE(defaultJobCount(), 1);
  EXPECT_NE(machineDescription().find("hardware threads"), std::string::npos);
}

}  // namespace
}  // namespace edwa
