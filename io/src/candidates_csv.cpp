// Candidate-pose CSV reader.
#include "vantage/io/candidates_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

double parseField(const std::string& field, const std::string& path, std::size_t line) {
  const std::string t = trim(field);
  if (t.empty()) throw InputError(path + ":" + std::to_string(line) + ": empty field");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE)
    throw InputError(path + ":" + std::to_string(line) + ": '" + t + "' is not a number");
  if (!std::isfinite(v)) throw InputError(path + ":" + std::to_string(line) + ": '" + t + "' is not finite");
  return v;
}

}  // namespace

std::vector<CandidateRow> readCandidatesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open candidates file '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file, expected header 'x,y,z,yaw'");
  std::string header;
  for (char c : line)
    if (c != ' ' && c != '\t' && c != '\r') header.push_back(c);
  if (header.size() >= 3 && static_cast<unsigned char>(header[0]) == 0xEF) header.erase(0, 3);  // UTF-8 BOM
  if (header != "x,y,z,yaw") {
    // Bytes outside printable ASCII are shown as \xNN: a binary file's first bytes would garble the terminal.
    std::string shown;
    for (const char c : trim(line).substr(0, 80)) {
      const auto u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7f) {
        shown.push_back(c);
      } else {
        char hex[5];
        std::snprintf(hex, sizeof hex, "\\x%02x", u);
        shown += hex;
      }
    }
    throw InputError(path + ":1: header must be 'x,y,z,yaw', got '" + shown + "'");
  }

  std::vector<CandidateRow> rows;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (fields.size() != 4)
      throw InputError(path + ":" + std::to_string(number) + ": expected 4 fields (x,y,z,yaw), got " +
                       std::to_string(fields.size()));
    rows.push_back({parseField(fields[0], path, number), parseField(fields[1], path, number),
                    parseField(fields[2], path, number), parseField(fields[3], path, number)});
  }
  if (in.bad()) throw FileError("error while reading '" + path + "'");
  if (rows.empty()) throw InputError(path + ": no candidate rows after the header");
  return rows;
}

std::string formatRoundTrip(double value) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

std::string formatShortest(double value) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

}  // namespace vantage::io
