// scheme/cluster_main.cpp: the executable's MPI start (docs/cluster.md).
//
// Under an MPI launcher every rank runs this executable. start_cluster() runs before Guile
// boots: ranks 1..N-1 become workers and exit without ever booting Guile; rank 0 installs the
// MPI backend as the backend of every <evaluator>, so scripts run unchanged.
#include "scheme/cluster_main.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>

#include <mpi.h>

#include "cluster/cluster.hpp"
#include "scheme/sim_glue.hpp"

namespace evo::guile {

int start_cluster(int* argc, char*** argv) {
  if (!cluster::launched_under_mpi()) return -1;
  cluster::Place place;
  try {
    place = cluster::init(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  if (place.size == 1) {  // a job of one rank: the thread backend, as without MPI
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
    return -1;
  }
  cluster::Options options;
  try {
    options = cluster::options_from_environment();
  } catch (const std::exception& e) {
    if (place.rank == 0) std::fprintf(stderr, "%s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  if (place.rank > 0) {
    const int status = cluster::run_worker(options);
    MPI_Finalize();
    return status;
  }
  cluster::install(place, options);
  cluster::install_abnormal_end_message();
  set_backend_factory([](unsigned) -> std::shared_ptr<sim::EvaluationBackend> { return cluster::current(); });
  set_checkpoint_observer([](const std::string& path) { cluster::note_checkpoint(path); });
  return -1;
}

}  // namespace evo::guile
