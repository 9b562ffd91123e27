#!/usr/bin/env bash
# The campaign as a Slurm job array: task T of N runs shard T/N on its node's
# cores, into one shared campaign directory (a shared file system), e.g.
#   sbatch --array=0-31 tools/campaign/slurm.sbatch
# then, on any node, tools/campaign/report.sh OUT DIGS BUILD/bin for the
# report. A failed or pre-empted task is simply resubmitted: finished digs
# are skipped. Settings: CAMPAIGN_DIGS (10000), CAMPAIGN_OUT, CAMPAIGN_BUILD.
#SBATCH --job-name=stickslip-campaign
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N tools/campaign/slurm.sbatch}"
root="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
count=$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))
task=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
exec "$root/tools/campaign/campaign.sh" --no-report \
  --digs "${CAMPAIGN_DIGS:-10000}" \
  --out "${CAMPAIGN_OUT:-$root/out/campaign}" \
  --build "${CAMPAIGN_BUILD:-$root/build/host-release}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$task/$count"
