// Runs the independent writers of the format tests: the Python scripts beside these tests
// (write_nifti.py, ...), with Debian's /usr/bin/python3 and its python3-<module> packages.
// A test whose writer's module is missing skips with a message naming the package.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace voxstore::testing {

// True when /usr/bin/python3 can import `module` (e.g. "nibabel").
bool PythonHasModule(const std::string& module);

// `text` in single quotes for the shell (REQUIRES: no single quote inside).
std::string ShellQuote(const std::string& text);

// Runs `/usr/bin/python3 tests/storage/sources/<script> <args>`; fails with the script's output.
::testing::AssertionResult RunPythonWriter(const std::string& script, const std::string& args);

}  // namespace voxstore::testing

// Skips the current test unless /usr/bin/python3 has `module` (from the Debian package `package`).
#define VOXSTORE_REQUIRE_PYTHON_MODULE(module, package)                                      \
  do {                                                                                       \
    if (!::voxstore::testing::PythonHasModule(module))                                       \
      GTEST_SKIP() << "needs /usr/bin/python3 with " module " (Debian package " package ")"; \
  } while (0)
