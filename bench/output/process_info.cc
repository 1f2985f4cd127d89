#include "bench/output/process_info.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <thread>

namespace ecaif::bench {

std::vector<std::string> ProcessArguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> arguments;
  std::string argument;
  while (std::getline(in, argument, '\0')) arguments.push_back(argument);
  return arguments;
}

MachineInfo ReadMachineInfo() {
  MachineInfo machine;
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) == 0) machine.hostname = host;
  machine.nproc = std::thread::hardware_concurrency();
  struct utsname uts {};
  if (uname(&uts) == 0) {
    machine.uname =
        std::string(uts.sysname) + " " + uts.release + " " + uts.version + " " + uts.machine;
  }
  return machine;
}

}  // namespace ecaif::bench
