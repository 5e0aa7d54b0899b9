// Multi-process: dsaa-launch's restart policy. A service that dies is restarted up to its
// max_restarts (new log <name>.restart<k>.log, the dead one's kept), the run still ends when the
// ends_run service finishes, and a death beyond the budget is a failure (exit 1).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dsaa/runtime/process.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string dir() {
  static const std::string d = ::testing::TempDir() + "/launch_restart_" + std::to_string(getpid());
  fs::create_directories(d);
  return d;
}
std::string script(const std::string& name, const std::string& body) {
  const std::string p = dir() + "/" + name;
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  chmod(p.c_str(), 0755);
  return p;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// A topology of `service` (a YAML flow map) and a service that ends the run after 3 s.
std::string topology(const std::string& name, const std::string& service) {
  std::ofstream(dir() + "/svc.yaml") << "service: {name: x}\n";
  const auto ender = script(name + "_ender.sh", "sleep 3; exit 0");
  const std::string topo = dir() + "/" + name + ".yaml";
  std::ofstream(topo) << "topology:\n  name: " << name << "\n  status_period_s: 1\n  services:\n"
                      << "    - " << service << "\n"
                      << "    - {name: ender, binary: " << ender << ", config: svc.yaml, ends_run: true}\n";
  return topo;
}
int run(const std::string& topo, const std::string& out) {
  auto p = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-launch", "--topology", topo, "--out", out,
                                         "--domain", std::to_string(180 + getpid() % 40)},
                                        out + ".log");
  const auto rc = p.wait_for(60s);
  return rc.value_or(-1);
}
}  // namespace

TEST(LaunchRestart, ADeadServiceIsRestartedAndTheRunEndsNormally) {
  // Fails the first time (leaves a marker), then runs until stopped.
  const auto flaky = script("flaky.sh", "if [ -f " + dir() + "/marker ]; then echo second life; exec sleep 30; fi\n"
                                        "touch " + dir() + "/marker; echo dying; exit 3");
  const std::string topo = topology("restart_test", "{name: flaky, binary: " + flaky + ", config: svc.yaml, max_restarts: 2}");
  const std::string out = dir() + "/out1";
  EXPECT_EQ(run(topo, out), 0) << slurp(out + ".log");
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("SERVICE DIED: flaky"), std::string::npos) << log;
  EXPECT_NE(log.find("RESTARTED flaky (1 of 2)"), std::string::npos) << log;
  EXPECT_EQ(log.find("RESTARTED flaky (2 of 2)"), std::string::npos) << log;
  EXPECT_NE(slurp(out + "/logs/flaky.log").find("dying"), std::string::npos);
  EXPECT_NE(slurp(out + "/logs/flaky.restart1.log").find("second life"), std::string::npos);
  EXPECT_NE(slurp(out + "/health_summary.csv").find("flaky,0,,,,,1"), std::string::npos) << slurp(out + "/health_summary.csv");
}

TEST(LaunchRestart, DeathsBeyondTheBudgetFailTheRun) {
  const auto always = script("always.sh", "echo dying again; exit 4");
  const std::string topo = topology("restart_test2", "{name: always, binary: " + always + ", config: svc.yaml, max_restarts: 2}");
  const std::string out = dir() + "/out2";
  EXPECT_EQ(run(topo, out), 1) << slurp(out + ".log");
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("RESTARTED always (2 of 2)"), std::string::npos) << log;
  EXPECT_NE(slurp(out + "/logs/always.restart2.log").find("dying again"), std::string::npos);
  EXPECT_NE(log.find("FAILURES reported above"), std::string::npos) << log;
  // The summary says how it ended, not what it last reported.
  EXPECT_NE(slurp(out + "/health_summary.csv").find("always,0,,,,DIED,2"), std::string::npos) << slurp(out + "/health_summary.csv");
}

TEST(LaunchRestart, AKilledServiceIsShownKilledWithinASecond) {
  // kill -9 of a service (no restart): the status table says KILLED with the signal at the next
  // status print (1 s), the summary KILLED, the run fails.
  const auto victim = script("victim.sh", "echo $$ > " + dir() + "/victim.pid; exec sleep 30");
  const auto killer = script("killer.sh", "while [ ! -s " + dir() + "/victim.pid ]; do sleep 0.05; done; kill -9 $(cat " + dir() +
                                              "/victim.pid); exec sleep 30");
  std::ofstream(dir() + "/svc.yaml") << "service: {name: x}\n";
  const auto ender = script("k_ender.sh", "sleep 3; exit 0");
  const std::string topo = dir() + "/kill_test.yaml";
  std::ofstream(topo) << "topology:\n  name: kill_test\n  status_period_s: 1\n  services:\n"
                      << "    - {name: victim, binary: " << victim << ", config: svc.yaml}\n"
                      << "    - {name: killer, binary: " << killer << ", config: svc.yaml}\n"
                      << "    - {name: ender, binary: " << ender << ", config: svc.yaml, ends_run: true}\n";
  const std::string out = dir() + "/out3";
  EXPECT_EQ(run(topo, out), 1) << slurp(out + ".log");
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("SERVICE DIED: victim"), std::string::npos) << log;
  EXPECT_NE(log.find("killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(slurp(out + "/health_summary.csv").find("victim,0,,,,KILLED,0"), std::string::npos) << slurp(out + "/health_summary.csv");
}

// stop_first (the main topology's recorder, docs/running.md): such a service gets SIGTERM and is
// waited for while every other service is still up; the others are signalled after it exits
// (its TERM handler waits 0.3 s before looking: a peer signalled with it would have stopped).
TEST(LaunchStopOrder, StopFirstServicesStopWhileTheirPeersAreStillUp) {
  const std::string marker = dir() + "/late_termed";
  fs::remove(marker);
  const auto first = script("first.sh", "trap 'sleep 0.3; if [ -f " + marker + " ]; then echo peer-already-stopping; else echo peer-still-up; fi; exit 0' TERM\n"
                                        "while :; do sleep 0.05; done");
  const auto late = script("late.sh", "trap 'touch " + marker + "; exit 0' TERM\nwhile :; do sleep 0.05; done");
  std::ofstream(dir() + "/svc.yaml") << "service: {name: x}\n";
  const auto ender = script("order_ender.sh", "sleep 2; exit 0");
  const std::string topo = dir() + "/stop_order.yaml";
  std::ofstream(topo) << "topology:\n  name: stop_order\n  status_period_s: 1\n  services:\n"
                      << "    - {name: first, binary: " << first << ", config: svc.yaml, stop_first: true}\n"
                      << "    - {name: late, binary: " << late << ", config: svc.yaml}\n"
                      << "    - {name: ender, binary: " << ender << ", config: svc.yaml, ends_run: true}\n";
  const std::string out = dir() + "/out_order";
  EXPECT_EQ(run(topo, out), 0) << slurp(out + ".log");
  EXPECT_NE(slurp(out + "/logs/first.log").find("peer-still-up"), std::string::npos) << slurp(out + "/logs/first.log");
  EXPECT_TRUE(fs::exists(marker)) << "the other service was never stopped";
}
