// Opens VTK files with VTK's own reader: check_vtk.py under Debian's python3
// (python3-vtk9). The test target defines FORCENET_PYTHON3 and CHECK_VTK.
#pragma once

#include <string>
#include <vector>

#include "run_command.hpp"

namespace forcenet::testing {

// Empty when check_vtk.py accepts every file and array named in args; otherwise
// its exit code and what it printed, for the failure message.
inline std::string check_vtk(const std::vector<std::string>& args) {
  std::string command = shell_quote(FORCENET_PYTHON3) + " " + shell_quote(CHECK_VTK);
  for (const auto& a : args) command += " " + shell_quote(a);
  const auto r = run_command(command);
  return r.exit_code == 0 ? std::string() : "exit " + std::to_string(r.exit_code) + ": " + r.out + r.err;
}

}  // namespace forcenet::testing
