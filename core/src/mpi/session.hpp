// The MPI session of a distributed run (docs/developer/distributed.md): started when mpirun
// launched the process, the world's rank and size, the few collectives the time loop needs.
#pragma once

#include <string>
#include <vector>

namespace cspm::mpi {

/// Whether mpirun (or another MPI launcher) started this process: then MPI is initialised on the
/// first call (and finalised at exit); else the run is the single process of a plain build.
bool launched();
/// This process's rank and the ranks of the run (0 and 1 when not launched).
int rank();
int size();
/// The ranks of the run on this machine (OpenMPI's OMPI_COMM_WORLD_LOCAL_SIZE; else 1).
int local_size();

/// Ends every rank of the run with `code` after logging `why` on this one: for an error on one
/// rank while the others may wait for it in an exchange (no rank is left hanging).
[[noreturn]] void abort(const std::string& why, int code);

/// Rank 0 tells the other ranks whether what it did since the gate was made succeeded: at
/// pass(), or by an exception that leaves the gate's scope on rank 0. The others wait in pass()
/// and throw InputError if rank 0 failed (its own error says why). A no-op when `on` is false.
class RootGate {
 public:
  explicit RootGate(bool on) : on_(on) {}
  RootGate(const RootGate&) = delete;
  RootGate& operator=(const RootGate&) = delete;
  ~RootGate();
  void pass();

 private:
  bool on_, passed_ = false;
};

double min(double v);
double max(double v);
double sum(double v);
int max(int v);
/// Every rank's rows of `width` doubles (the first an id), on every rank, in id order.
std::vector<double> ordered_rows(const std::vector<double>& rows, int width);
/// root's text, on every rank.
std::string broadcast(const std::string& text, int root = 0);
/// root's n numbers, into v on every rank.
void broadcast(double* v, int n, int root);
void barrier();

}  // namespace cspm::mpi
