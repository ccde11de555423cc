// The MPI session (session.hpp): MPI_Init_thread on first use when mpirun started the process,
// MPI_Finalize at exit; the collectives of the time loop on MPI_COMM_WORLD.
#include "session.hpp"

#include <mpi.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace cspm::mpi {

namespace {

void finalize() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}

/// Initialises MPI once (the threads of a rank never call MPI: FUNNELED).
bool started() {
  static const bool on = [] {
    if (!launched()) return false;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit(finalize);
    return true;
  }();
  return on;
}

}  // namespace

bool launched() {
  // OpenMPI's and the PMI launchers' (MPICH, Slurm) variables.
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

int rank() {
  int r = 0;
  if (started()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int n = 1;
  if (started()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void abort(const std::string& why, int code) {
  spdlog::error("rank {} of {}: {}; ending every rank of the run", rank(), size(), why);
  spdlog::default_logger()->flush();
  if (started()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

namespace {
template <class T>
T all(T v, MPI_Datatype type, MPI_Op op) {
  if (size() > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, type, op, MPI_COMM_WORLD);
  return v;
}
}  // namespace

double min(double v) {
  return all(v, MPI_DOUBLE, MPI_MIN);
}
double max(double v) {
  return all(v, MPI_DOUBLE, MPI_MAX);
}
double sum(double v) {
  return all(v, MPI_DOUBLE, MPI_SUM);
}
int max(int v) {
  return all(v, MPI_INT, MPI_MAX);
}

std::string broadcast(const std::string& text, int root) {
  if (size() == 1) return text;
  int n = int(text.size());
  MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD);
  std::string s = rank() == root ? text : std::string(std::size_t(n), '\0');
  MPI_Bcast(s.data(), n, MPI_CHAR, root, MPI_COMM_WORLD);
  return s;
}

void barrier() {
  if (size() > 1) MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace cspm::mpi
