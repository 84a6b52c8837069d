#!/bin/bash
# A fowtccd sweep as a Slurm batch job: K = nodes x ntasks-per-node MPI
# processes, each solving the wind cases of one plant on cpus-per-task
# threads; rank 0 hands out the plants and alone writes the results store.
#
#   sbatch docs/slurm-sweep.sh            (from the checkout, after the build)
#
# Resume: the store keeps every finished plant, so the same command run
# again (by hand, or by Slurm after a requeue or a lost node) evaluates
# only the rest. OUT must be on the filesystem every node sees, and on one
# with working POSIX locks for SQLite (Lustre, GPFS, BeeGFS; not NFS
# without a lock daemon); only rank 0 opens the store.
#SBATCH --job-name=fowtccd-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=fowtccd-sweep-%j.log
set -euo pipefail

OUT=${OUT:-$PWD/out/sweep60}          # shared filesystem
FOWTCCD=${FOWTCCD:-$PWD/build/apps/fowtccd}

# One thread per CPU Slurm gave each task, and no BLAS threads on top.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

# srun starts the ranks (OpenMPI 4.1 built with PMIx; --kill-on-bad-exit
# ends the job when a rank dies instead of leaving rank 0 waiting).
# Where srun has no PMIx, use instead:
#   mpirun --map-by ppr:${SLURM_NTASKS_PER_NODE}:node:PE=${SLURM_CPUS_PER_TASK} "$FOWTCCD" sweep ...
srun --mpi=pmix --kill-on-bad-exit=1 --cpus-per-task="$SLURM_CPUS_PER_TASK" \
  "$FOWTCCD" sweep --grid=60x60 --theta-max-deg=6 \
  --threads="$SLURM_CPUS_PER_TASK" --out="$OUT"
