// CSV loading for the public system-identification datasets of ../shared/data (EMPS, Bouc-Wen,
// Cascaded Tanks): named numeric columns, blank fields allowed (Cascaded Tanks' Ts column).
#pragma once

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "motiongen/core/error.hpp"

namespace motiongen::examples::sysid {

using Columns = std::map<std::string, std::vector<double>>;

/// Reads a CSV with a header row; quotes around names are dropped; blank fields become NaN.
inline Columns read_csv(const std::filesystem::path& path) {
  std::ifstream f(path);
  check(f.good(), path.string(), ": cannot open");
  std::string line;
  check(static_cast<bool>(std::getline(f, line)), path.string(), ": empty file");
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      std::string n;
      for (char c : cell)
        if (c != '"' && c != '\r' && c != ' ') n += c;
      names.push_back(n);
    }
  }
  Columns cols;
  for (const auto& n : names)
    if (!n.empty()) cols[n];
  std::size_t row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (!std::getline(ss, cell, ',')) cell.clear();
      if (names[k].empty()) continue;
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cell.empty() && cell != "\r") {
        try {
          v = std::stod(cell);
        } catch (const std::exception&) {
          fail(path.string(), ": row ", row, ", column '", names[k], "': not a number: '", cell, "'");
        }
      }
      cols[names[k]].push_back(v);
    }
  }
  return cols;
}

inline const std::vector<double>& column(const Columns& c, const std::string& name, const std::filesystem::path& path) {
  const auto it = c.find(name);
  check(it != c.end(), path.string(), ": no column '", name, "'");
  return it->second;
}

}  // namespace motiongen::examples::sysid
