// Secured start-up under Fast DDS 2.9.1 (docs/security.md, "Start-up"): ten secured services
// started at the same moment, without the launcher's pacing — the case in which 2.9.1 leaves
// some pairs of participants unauthenticated for good. Each service's join check
// (runtime::Participant) makes its participant anew when a peer's handshake never completes.
// Checked: every service is heard, joins (its log says so), and reports no peer still
// unauthenticated (health gauge dds.unauthenticated_peers, set for peers discovered more than
// 2 x kJoinStuckS ago) once all have been up that long; the test prints the rejoins and join times.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;

TEST(SecuredStartup, TenServicesAtOnceAllAuthenticate) {
  constexpr int kServices = 10;
  const std::string dir = itest::scratch_dir("dds_security_startup");
  const int domain = itest::unique_domain(41);
  setenv("DSAA_DDS_SECURITY", "on", 1);  // the services inherit it
  const std::string cfg = itest::patched_config("navigation", dir);

  // The test's own participant (identity harness) joins first, alone.
  runtime::DdsSecurity sec = runtime::security_from_env("harness");
  runtime::Participant probe("startup_probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "", {}, sec);
  itest::HealthWatch health(probe);

  std::vector<runtime::ChildProcess> procs;
  for (int i = 0; i < kServices; ++i) {
    const std::string name = "nav" + std::to_string(i);
    procs.push_back(runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/navigation", "--config", cfg, "--domain",
                                                  std::to_string(domain), "--name", name},
                                                 dir + "/" + name + ".log"));
  }
  auto all = [&](const std::function<bool(const std::string&)>& pred) {
    for (int i = 0; i < kServices; ++i)
      if (!pred("nav" + std::to_string(i))) return false;
    return true;
  };
  // Heard: each joined (its heartbeat starts after its join check) and the probe authenticated it.
  const bool heard = itest::wait_until([&] { return all([&](const std::string& n) { return health.latest(n).has_value(); }); }, 120s);
  std::string missing;
  for (int i = 0; i < kServices; ++i)
    if (!health.latest("nav" + std::to_string(i))) missing += " nav" + std::to_string(i);
  ASSERT_TRUE(heard) << "not heard:" << missing << "\n" << itest::tail(dir + "/nav0.log");

  // Every service up 2 x kJoinStuckS + 1 s past its join: the gauge then covers every pair.
  const double settle = 2 * runtime::Participant::kJoinStuckS + 1;
  ASSERT_TRUE(itest::wait_until(
      [&] {
        return all([&](const std::string& n) {
          const auto h = health.latest(n);
          return h && h->uptime_s() > settle && health.counter(n, "dds.unauthenticated_peers") >= 0;
        });
      },
      60s));
  long long rejoins = 0;
  std::vector<double> joins;
  const std::regex joined(R"(DDS Security: joined in ([0-9.]+) s, (\d+) peer\(s\) authenticated, (\d+) rejoin)");
  for (int i = 0; i < kServices; ++i) {
    const std::string n = "nav" + std::to_string(i);
    EXPECT_EQ(health.counter(n, "dds.unauthenticated_peers"), 0) << n << "\n" << itest::tail(dir + "/" + n + ".log", 30);
    rejoins += std::max(0LL, health.counter(n, "dds.rejoins"));
    std::ifstream log(dir + "/" + n + ".log");
    std::stringstream text;
    text << log.rdbuf();
    const std::string s = text.str();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(s, m, joined)) << n << " logged no join\n" << itest::tail(dir + "/" + n + ".log");
    joins.push_back(std::stod(m[1]));
    EXPECT_EQ(s.find("joined with peers still unauthenticated"), std::string::npos) << n;
  }
  std::sort(joins.begin(), joins.end());
  std::printf("| %d secured services at once | rejoins %lld | join median %.2f s, max %.2f s |\n", kServices, rejoins,
              joins[joins.size() / 2], joins.back());
  for (auto& p : procs) p.stop(std::chrono::milliseconds(20000));
  unsetenv("DSAA_DDS_SECURITY");
}
