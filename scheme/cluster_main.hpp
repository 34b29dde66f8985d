// scheme/cluster_main.hpp: the executable's MPI start, before Guile boots (docs/cluster.md).
#pragma once

namespace evo::guile {
/// Under an MPI launcher: initialises MPI; on ranks 1..N-1 runs the worker loop and returns
/// its exit status (the process then exits without booting Guile); on rank 0 installs the MPI
/// backend as the backend of every evaluator and returns -1. Not under MPI: returns -1.
int start_cluster(int* argc, char*** argv);
}  // namespace evo::guile
