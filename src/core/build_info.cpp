#include "uabs/core/build_info.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <thread>

#ifndef UABS_VERSION
#define UABS_VERSION "unknown"
#endif
#include "git_describe.hpp"  // UABS_GIT, written at build time
#ifndef UABS_BUILD_TYPE
#define UABS_BUILD_TYPE "unknown"
#endif
#ifndef UABS_ARCH_FLAGS
#define UABS_ARCH_FLAGS ""
#endif

namespace uabs {

nlohmann::ordered_json buildInfo() {
  return {{"version", UABS_VERSION},
          {"git", UABS_GIT},
          {"compiler", std::string("g++ ") + __VERSION__},
          {"build_type", UABS_BUILD_TYPE},
          {"arch_flags", UABS_ARCH_FLAGS}};
}

nlohmann::ordered_json machineInfo() {
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line)) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  double mem_gib = 0.0;
  std::ifstream mem("/proc/meminfo");
  while (std::getline(mem, line)) {
    if (line.rfind("MemTotal:", 0) == 0) {
      mem_gib = std::stod(line.substr(9)) / (1024.0 * 1024.0);
      break;
    }
  }
  utsname u{};
  ::uname(&u);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return {{"hostname", host},
          {"cpu", cpu},
          {"cores", std::thread::hardware_concurrency()},
          {"memory_gib", static_cast<double>(static_cast<long>(mem_gib * 10.0 + 0.5)) / 10.0},
          {"os", std::string(u.sysname) + " " + u.release}};
}

std::string nowIso8601() {
  const std::time_t now = std::time(nullptr);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
  return buf;
}

}  // namespace uabs
