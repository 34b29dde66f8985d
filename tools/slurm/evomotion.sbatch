#!/bin/bash
# tools/slurm/evomotion.sbatch: an evomotion run as a Slurm batch job that survives its time
# limit (docs/cluster.md, "A Slurm batch script"). Submit it with the example script and its
# options after the file name:
#
#   sbatch tools/slurm/evomotion.sbatch examples/walk.scm --pop 5000 --generations 200 --islands 8
#
# The run's directory is EVO_OUT (default runs/$SLURM_JOB_NAME: the same for every
# resubmission of the job, unlike the job id), on a file system every node and the submitting
# host share; its checkpoints are EVO_OUT/checkpoints. If that holds a checkpoint, the job
# resumes it (the script's --resume) instead of starting afresh, so the same sbatch command
# continues a job the scheduler ended at its time limit: `sbatch --dependency=afterany:JOBID
# tools/slurm/evomotion.sbatch ...` queues the continuation. The result does not depend on the
# node or rank count it resumes on.
#
# Environment (export it before sbatch, which passes it on):
#   EVOMOTION  the executable, the same installed file on every node (default: evomotion on PATH)
#   EVO_OUT    the run directory (default runs/$SLURM_JOB_NAME)
#   EVO_LAUNCH the launcher (default srun; "mpirun" inside the allocation works too; the
#              ctest sets "mpirun -np 2 --oversubscribe" to run this file's command line here)
#SBATCH --job-name=evomotion
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=evomotion-%x-%j.log
#SBATCH --open-mode=append
# Slurm sends SIGTERM to the job's steps at the time limit and SIGKILL KillWait seconds later
# (30 by default): rank 0 then names the last complete checkpoint, which is all a resume needs.
set -euo pipefail

script=${1:?usage: sbatch evomotion.sbatch SCRIPT [SCRIPT OPTIONS...]}
shift
evomotion=${EVOMOTION:-evomotion}
out=${EVO_OUT:-runs/${SLURM_JOB_NAME:-evomotion}}
read -r -a launch <<< "${EVO_LAUNCH:-srun}"

# One rank per node, each evaluating with its task's cores; rank 0 evaluates too, with one core
# kept for coordinating (docs/cluster.md, "Settings").
cpus=${SLURM_CPUS_PER_TASK:-1}
export EVO_MPI_WORKER_THREADS=${EVO_MPI_WORKER_THREADS:-$cpus}
export EVO_MPI_ROOT_THREADS=${EVO_MPI_ROOT_THREADS:-$((cpus > 1 ? cpus - 1 : 0))}

mkdir -p "$out"
resume=()
if compgen -G "$out/checkpoints/checkpoint-[0-9]*.scm" > /dev/null; then
  resume=(--resume)
  echo "evomotion.sbatch: resuming the run in $out"
else
  echo "evomotion.sbatch: starting the run in $out"
fi
exec "${launch[@]}" "$evomotion" "$script" --out "$out" "${resume[@]}" "$@"
