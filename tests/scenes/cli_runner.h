// Runs the `tessera` executable (its path: the TESSERA_CLI macro, from CMake) as a process with
// stdout and stderr captured in files, for the command-line tests of tests/scenes and
// tests/imagecompare.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace tessera::test {

/// `s` quoted for sh.
inline std::string quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct Result {
  int status = -1;
  std::string out, err;
};

/// `tessera ARGS` as one sh command line.
inline std::string commandLine(const std::vector<std::string>& args) {
  std::string cmd = quote(TESSERA_CLI);
  for (const std::string& a : args) {
    cmd += ' ';  // appended piecewise: GCC 12 misreports " " + string (-Wrestrict)
    cmd += quote(a);
  }
  return cmd;
}

/// Runs `tessera ARGS` (stdin empty, not a terminal).
inline Result runTessera(const std::vector<std::string>& args) {
  TempDir io;
  const std::string cmd =
      commandLine(args) + " >" + quote(io / "out") + " 2>" + quote(io / "err") + " </dev/null";
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = readText(io.path / "out");
  r.err = readText(io.path / "err");
  return r;
}

/// Runs several `tessera` command lines at once (each process mostly waits for its shared
/// libraries to load, so this saves most of the time of running them one by one).
inline std::vector<Result> runAll(const std::vector<std::vector<std::string>>& argsList) {
  TempDir io;
  std::string script;
  for (size_t i = 0; i < argsList.size(); ++i) {
    const std::string n = std::to_string(i);
    // Appended piecewise: GCC 12 misreports "(" + string (-Wrestrict).
    script += '(';
    script += commandLine(argsList[i]);
    script += " >" + quote(io / ("out" + n)) + " 2>" + quote(io / ("err" + n)) +
              " </dev/null; echo $? >" + quote(io / ("status" + n)) + ") &\n";
  }
  script += "wait\n";
  const std::string file = io.write("run.sh", script);
  if (std::system(("sh " + quote(file)).c_str()) != 0) ADD_FAILURE() << "sh failed";
  std::vector<Result> results(argsList.size());
  for (size_t i = 0; i < argsList.size(); ++i) {
    const std::string n = std::to_string(i);
    results[i].status = std::atoi(readText(io.path / ("status" + n)).c_str());
    results[i].out = readText(io.path / ("out" + n));
    results[i].err = readText(io.path / ("err" + n));
  }
  return results;
}

}  // namespace tessera::test
