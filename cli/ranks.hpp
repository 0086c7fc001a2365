// The processes of one `vantage` run. Started by mpirun (and built with VANTAGE_WITH_MPI), every
// process is one rank of MPI_COMM_WORLD and the commands that can shard their work (`score`) give
// each rank one fixed contiguous block and gather the results on rank 0 in input order, so the
// output is byte-identical to one process. Started any other way it is one process and MPI is never
// initialised (no MPI runtime is needed to run it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vantage::cli {

class Ranks {
 public:
  /// Initialises MPI when the process was started by an MPI launcher; call once, first in main().
  Ranks(int* argc, char*** argv);
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  /// The instance main() created (size 1 before).
  [[nodiscard]] static const Ranks& world() noexcept;

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool root() const noexcept { return rank_ == 0; }

  /// This rank's block [begin, end) of n items: rank r gets items [r·n/size, (r+1)·n/size).
  [[nodiscard]] std::pair<std::size_t, std::size_t> block(std::size_t n) const noexcept;

  /// Concatenates every rank's `mine` (its block of n items, `width` values per item) on rank 0, in
  /// rank order; other ranks get an empty vector. One process: `mine` itself.
  [[nodiscard]] std::vector<double> gather(const std::vector<double>& mine, std::size_t n,
                                           std::size_t width) const;
  [[nodiscard]] std::vector<std::uint64_t> gather(const std::vector<std::uint64_t>& mine, std::size_t n,
                                                  std::size_t width) const;

  /// Every rank's bytes on rank 0, indexed by rank; other ranks get an empty vector. One process:
  /// {mine}.
  [[nodiscard]] std::vector<std::string> gather(const std::string& mine) const;

  /// Ends every rank with `status` (a rank that failed while the others wait in a gather).
  [[noreturn]] void abort(int status) const;

 private:
  Ranks() = default;  // the single process world() returns before main() made its instance
  int rank_ = 0;
  int size_ = 1;
  [[maybe_unused]] bool mpi_ = false;  // read only where the program is built with MPI
};

}  // namespace vantage::cli
