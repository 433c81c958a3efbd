#include "lab/trials/mpi_world.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "core/error.hpp"

#ifdef MPSOIL_HAVE_MPI
#include <mpi.h>
#endif

namespace mpsoil::trials {

namespace {

// The rank count mpirun (OpenMPI, or a PMI launcher) gave this process.
int launched_ranks() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return 1;
}

[[maybe_unused]] int launched_local_ranks() {
  for (const char* var : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return launched_ranks();
}

}  // namespace

bool built_with_mpi() {
#ifdef MPSOIL_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld& MpiWorld::get() {
  static MpiWorld world;
  return world;
}

MpiWorld::MpiWorld() {
  const int ranks = launched_ranks();
  if (ranks <= 1) return;
#ifdef MPSOIL_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  local_size_ = launched_local_ranks();
#else
  throw InputError(fmt::format(
      "mpsoil was started as {} MPI ranks but was built without MPI (install libopenmpi-dev and rebuild: "
      "scripts/install-deps.sh does both); run it without mpirun to use this machine's cores",
      ranks));
#endif
}

MpiWorld::~MpiWorld() {
#ifdef MPSOIL_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
}

int MpiWorld::cores() const {
  const int machine = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, machine / local_size_);
}

void MpiWorld::send([[maybe_unused]] int to, [[maybe_unused]] int tag,
                    [[maybe_unused]] const std::string& text) const {
#ifdef MPSOIL_HAVE_MPI
  if (!initialised_) return;
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
#endif
}

std::optional<std::pair<int, std::string>> MpiWorld::poll([[maybe_unused]] int tag) const {
#ifdef MPSOIL_HAVE_MPI
  if (!initialised_) return std::nullopt;
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &arrived, &status);
  if (!arrived) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return std::make_pair(status.MPI_SOURCE, std::move(text));
#else
  return std::nullopt;
#endif
}

void MpiWorld::abort(int exit_code) const {
#ifdef MPSOIL_HAVE_MPI
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

}  // namespace mpsoil::trials
