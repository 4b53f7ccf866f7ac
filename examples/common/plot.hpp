// Figures of the examples: each example writes CSV/JSON into its --out folder, then runs its own
// matplotlib script (examples/<module>/plot_<example>.py) on that folder. Python is never needed
// to build or to pass the unit tests: without a Python that imports matplotlib (Debian
// python3-matplotlib) the figures are skipped with one line on stdout and the example's exit
// status is unchanged; a script that runs and fails makes the example fail, so the smoke tests
// catch broken scripts.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace motiongen::examples {

/// `s` in single quotes for /bin/sh (a quote inside becomes '\'').
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Exit status of a shell command (-1 if it did not exit normally).
inline int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
}

/// Where to look for a Python with matplotlib: python3, then /usr/bin/python3 (the Debian
/// interpreter, when python3 on PATH is another one); $MOTIONGEN_PYTHON, if set, is the only
/// candidate (MOTIONGEN_PYTHON=none skips the figures).
inline std::vector<std::string> python_candidates() {
  if (const char* env = std::getenv("MOTIONGEN_PYTHON"); env != nullptr && *env != '\0') return {env};
  return {"python3", "/usr/bin/python3"};
}

/// The first candidate that imports matplotlib.
inline std::optional<std::string> find_matplotlib_python() {
  for (const auto& python : python_candidates())
    if (run_shell(shell_quote(python) + " -c 'import matplotlib' >/dev/null 2>&1") == 0) return python;
  return std::nullopt;
}

/// Runs `<python> <script> <out_dir>` and lists the PNG files it wrote. `script` relative to
/// examples/ (e.g. "kinematics/plot_models_kinematics.py"). Returns false only if the script ran
/// and failed (non-zero exit, or no figure written); a missing matplotlib returns true.
inline bool run_plot_script(const std::filesystem::path& script, const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  const fs::path path = script.is_absolute() ? script : fs::path(MOTIONGEN_EXAMPLES_DIR) / script;
  const auto python = find_matplotlib_python();
  if (!python) {
    std::cout << "Figures skipped: no Python with matplotlib (tried";
    for (const auto& candidate : python_candidates()) std::cout << " " << candidate;
    std::cout << "; Debian: apt-get install python3-matplotlib, or set MOTIONGEN_PYTHON); the CSV files hold the data\n";
    return true;
  }
  std::cout << std::flush;
  const auto since = fs::file_time_type::clock::now();
  const auto t0 = std::chrono::steady_clock::now();
  const int status = run_shell(shell_quote(*python) + " " + shell_quote(path.string()) + " " +
                               shell_quote(out_dir.string()));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> written;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec))
    if (e.path().extension() == ".png" && e.last_write_time(ec) >= since) written.push_back(e.path().filename().string());
  std::sort(written.begin(), written.end());
  if (status != 0 || written.empty()) {
    std::cerr << "Figures FAILED: '" << *python << " " << path.string() << " " << out_dir.string() << "' "
              << (status != 0 ? "exited with status " + std::to_string(status) : std::string("wrote no PNG file"))
              << " (a broken plot script; the CSV files are written)\n";
    return false;
  }
  char took[32];
  std::snprintf(took, sizeof took, "%.1f s", seconds);
  std::cout << "Figures (matplotlib, " << *python << " " << path.filename().string() << ", " << took << ") in "
            << out_dir.string() << ":";
  for (const auto& w : written) std::cout << " " << w;
  std::cout << "\n";
  return true;
}

}  // namespace motiongen::examples
