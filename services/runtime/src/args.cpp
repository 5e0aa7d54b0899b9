#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "dsaa/runtime/service.hpp"

namespace dsaa::runtime {

Options parse_options(int argc, char** argv, const std::string& service) {
  Options o;
  auto need = [&](int& i, const std::string& flag) -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" || a == "-c") o.config_path = need(i, a);
    else if (a == "--log-level") o.log_level = need(i, a);
    else if (a == "--name") o.name = need(i, a);
    else if (a == "--set") {
      const std::string v = need(i, a);
      if (v.find('=') == std::string::npos || v.front() == '=')
        throw std::invalid_argument("--set needs KEY=VALUE (got '" + v + "')");
      o.overrides.push_back(v);
    }
    else if (a == "--domain") {
      const std::string v = need(i, a);
      try {
        o.domain_id = std::stoi(v);
      } catch (...) {
        throw std::invalid_argument("--domain must be an integer (got '" + v + "')");
      }
      if (o.domain_id < 0 || o.domain_id > 232) throw std::invalid_argument("--domain must be in [0, 232]");
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: " << service << " --config FILE [--set KEY=VALUE]... [--log-level trace|debug|info|warn|error] [--name NAME] [--domain N]\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "' (try --help)");
    }
  }
  if (o.config_path.empty()) throw std::invalid_argument("--config FILE is required");
  if (!o.log_level.empty() && spdlog::level::from_str(o.log_level) == spdlog::level::off && o.log_level != "off")
    throw std::invalid_argument("--log-level '" + o.log_level + "' is not one of trace, debug, info, warn, error, off");
  return o;
}

}  // namespace dsaa::runtime
