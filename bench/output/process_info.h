#pragma once

// What the manifest records about the process and the machine that ran a batch.

#include <string>
#include <vector>

namespace ecaif::bench {

// Returns this process's command line (/proc/self/cmdline), empty when it cannot be read.
std::vector<std::string> ProcessArguments();

// The machine a batch ran on.
struct MachineInfo {
  // The host name, empty when it cannot be read.
  std::string hostname;
  // Hardware threads (std::thread::hardware_concurrency; 0 when unknown).
  unsigned nproc = 0;
  // "sysname release version machine" from uname(2), empty when it fails.
  std::string uname;
};

// Returns the machine this process runs on.
MachineInfo ReadMachineInfo();

}  // namespace ecaif::bench
