// tests/cluster/impostor.cpp: a worker rank from "another build", for the handshake test of
// tools/mpi-test. It says hello with an identity no evomotion build has, and reports what rank
// 0 answered (rank 0 should refuse it and abort the job).
#include <mpi.h>

#include <cstdio>
#include <string>

#include "cluster/protocol.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  using namespace evo::cluster::detail;
  send(std::string("evomotion 0.0.0-impostor wire 0"), 0, kHello);
  MPI_Status st;
  MPI_Probe(0, kVerdict, MPI_COMM_WORLD, &st);
  std::string verdict;
  receive(st, verdict);
  std::printf("impostor: rank 0 %s\n", !verdict.empty() && verdict[0] == 1 ? "welcomed me" : "refused me");
  MPI_Finalize();
  return 0;
}
