// See ranks.hpp.
#include "ranks.hpp"

#include <cstdlib>

#ifdef VANTAGE_HAVE_MPI
#include <mpi.h>
#endif

namespace vantage::cli {
namespace {

const Ranks* g_world = nullptr;

#ifdef VANTAGE_HAVE_MPI
// Whether an MPI launcher started this process (OpenMPI's mpirun, or a PMI/PMIx launcher such as
// srun): only then is MPI initialised, so a plain run needs no MPI runtime and starts no daemon.
bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

template <class T>
std::vector<T> gatherBlocks(const std::vector<T>& mine, std::size_t n, std::size_t width, int size, int rank,
                            MPI_Datatype type) {
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) {
    const std::size_t b = n * static_cast<std::size_t>(r) / static_cast<std::size_t>(size);
    const std::size_t e = n * static_cast<std::size_t>(r + 1) / static_cast<std::size_t>(size);
    counts[static_cast<std::size_t>(r)] = static_cast<int>((e - b) * width);
    displs[static_cast<std::size_t>(r)] = static_cast<int>(b * width);
  }
  std::vector<T> all(rank == 0 ? n * width : 0);
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), type, all.data(), counts.data(), displs.data(), type,
              0, MPI_COMM_WORLD);
  return all;
}
#endif

}  // namespace

Ranks::Ranks(int* argc, char*** argv) {
#ifdef VANTAGE_HAVE_MPI
  if (launchedByMpi()) {
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    mpi_ = true;
  }
#else
  (void)argc;
  (void)argv;
#endif
  g_world = this;
}

Ranks::~Ranks() {
#ifdef VANTAGE_HAVE_MPI
  if (mpi_) MPI_Finalize();
#endif
  if (g_world == this) g_world = nullptr;
}

const Ranks& Ranks::world() noexcept {
  static const Ranks single;
  return g_world ? *g_world : single;
}

std::pair<std::size_t, std::size_t> Ranks::block(std::size_t n) const noexcept {
  const auto r = static_cast<std::size_t>(rank_), s = static_cast<std::size_t>(size_);
  return {n * r / s, n * (r + 1) / s};
}

std::vector<double> Ranks::gather(const std::vector<double>& mine, std::size_t n, std::size_t width) const {
#ifdef VANTAGE_HAVE_MPI
  if (mpi_ && size_ > 1) return gatherBlocks(mine, n, width, size_, rank_, MPI_DOUBLE);
#endif
  (void)n;
  (void)width;
  return mine;
}

std::vector<std::uint64_t> Ranks::gather(const std::vector<std::uint64_t>& mine, std::size_t n,
                                         std::size_t width) const {
#ifdef VANTAGE_HAVE_MPI
  if (mpi_ && size_ > 1) return gatherBlocks(mine, n, width, size_, rank_, MPI_UINT64_T);
#endif
  (void)n;
  (void)width;
  return mine;
}

std::vector<std::string> Ranks::gather(const std::string& mine) const {
#ifdef VANTAGE_HAVE_MPI
  if (mpi_ && size_ > 1) {
    const auto n = static_cast<std::size_t>(size_);
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(rank_ == 0 ? n : 0), displs(rank_ == 0 ? n : 0);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      std::size_t at = 0;
      for (std::size_t r = 0; r < n; ++r) {
        displs[r] = static_cast<int>(at);
        at += static_cast<std::size_t>(lengths[r]);
      }
      all.resize(at);
    }
    MPI_Gatherv(mine.data(), length, MPI_BYTE, all.data(), lengths.data(), displs.data(), MPI_BYTE, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0)
      for (std::size_t r = 0; r < n; ++r)
        out.push_back(all.substr(static_cast<std::size_t>(displs[r]), static_cast<std::size_t>(lengths[r])));
    return out;
  }
#endif
  return {mine};
}

void Ranks::abort(int status) const {
#ifdef VANTAGE_HAVE_MPI
  if (mpi_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

}  // namespace vantage::cli
