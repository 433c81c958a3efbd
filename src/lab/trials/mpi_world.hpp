#pragma once
// The MPI ranks a study runs on. `mpirun -n K mpsoil sweep ...` makes K
// ranks; rank 0 leads (decides the trials, keeps the journal, writes the
// reports) and every rank runs its share of the trials. Started without
// mpirun, or built without MPI, the world is this one process.
//
// The ranks only wait in non-blocking polls with sleeps: a blocking MPI
// call spins a core, and the cores belong to the trial processes.
#include <optional>
#include <string>
#include <utility>

namespace mpsoil::trials {

class MpiWorld {
 public:
  // Initialises MPI on first use when this process was started by mpirun
  // with more than one rank; throws InputError when mpsoil was built
  // without MPI and yet started as several ranks.
  static MpiWorld& get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool leader() const { return rank_ == 0; }
  // Cores this rank may use: the machine's, shared among the ranks on it.
  int cores() const;

  void send(int to, int tag, const std::string& text) const;
  // A message with `tag` from any rank, if one has arrived: (from, text).
  std::optional<std::pair<int, std::string>> poll(int tag) const;
  // Ends every rank (after a fatal error on one of them).
  [[noreturn]] void abort(int exit_code) const;

  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

 private:
  MpiWorld();
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool initialised_ = false;
};

// Whether this binary was built with MPI.
bool built_with_mpi();

}  // namespace mpsoil::trials
