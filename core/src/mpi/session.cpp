// The MPI session (session.hpp): MPI_Init_thread on first use when mpirun started the process,
// MPI_Finalize at exit; the collectives of the time loop on MPI_COMM_WORLD.
#include "session.hpp"

#include <mpi.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cspm/errors.hpp>
#include <cstdlib>
#include <numeric>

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

int local_size() {
  const char* n = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  return n ? std::max(1, std::atoi(n)) : 1;
}

void abort(const std::string& why, int code) {
  spdlog::error("{}; rank {} of {} ends every rank of the run", why, rank(), size());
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

std::vector<double> ordered_rows(const std::vector<double>& rows, int width) {
  const int n = size(), count = int(rows.size());
  std::vector<int> counts(static_cast<std::size_t>(n)), displs(static_cast<std::size_t>(n) + 1, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::partial_sum(counts.begin(), counts.end(), displs.begin() + 1);
  std::vector<double> all(std::size_t(displs.back()));
  MPI_Allgatherv(rows.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  const std::size_t w = std::size_t(width), m = all.size() / w;
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return all[w * a] < all[w * b]; });
  std::vector<double> out(all.size());
  for (std::size_t k = 0; k < m; ++k)
    std::copy_n(all.begin() + std::ptrdiff_t(w * order[k]), w, out.begin() + std::ptrdiff_t(w * k));
  return out;
}

RootGate::~RootGate() {
  if (!on_ || passed_ || rank() != 0) return;
  int ok = 0;  // rank 0 left by an exception: the others are told, and throw too
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
}

void RootGate::pass() {
  if (!on_) return;
  passed_ = true;
  int ok = 1;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) throw InputError("rank 0 could not prepare the run (its error says why)");
}

std::string broadcast(const std::string& text, int root) {
  if (size() == 1) return text;
  int n = int(text.size());
  MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD);
  std::string s = rank() == root ? text : std::string(std::size_t(n), '\0');
  MPI_Bcast(s.data(), n, MPI_CHAR, root, MPI_COMM_WORLD);
  return s;
}

void broadcast(double* v, int n, int root) {
  if (size() > 1) MPI_Bcast(v, n, MPI_DOUBLE, root, MPI_COMM_WORLD);
}

void barrier() {
  if (size() > 1) MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace cspm::mpi
