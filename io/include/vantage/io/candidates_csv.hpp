// Candidate-pose CSV files: the input of `vantage score`. Header `x,y,z,yaw`; z is the sensor
// origin's height in metres, yaw in radians.
#pragma once

#include <string>
#include <vector>

namespace vantage::io {

/// One row of a candidates file: sensor origin (x, y, z) and heading yaw (radians).
struct CandidateRow {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

/// Reads a candidates CSV. Throws vantage::FileError when the file cannot be read and
/// vantage::InputError (naming the line) on a wrong header, a wrong field count, a field that is
/// not a finite number, or a file without rows.
[[nodiscard]] std::vector<CandidateRow> readCandidatesCsv(const std::string& path);

/// Formats a double so that it round-trips exactly (printf "%.17g").
[[nodiscard]] std::string formatRoundTrip(double value);

/// The shortest decimal that reads back as exactly `value` ("0.1", not "0.10000000000000001"), for
/// messages and documented defaults that a person reads.
[[nodiscard]] std::string formatShortest(double value);

}  // namespace vantage::io
