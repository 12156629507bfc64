#!/bin/bash
# Run scripts/sweep-array.sbatch for real on this one machine: Debian's slurm-wlm (slurmctld and
# slurmd on localhost) with munge, a 4-task array of a small sweep, then the merge; stop the
# daemons. Needs root (apt, munge, slurm). Usage: scripts/slurm-local.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-$PWD/out/slurm-sweep}
QSLS=$PWD/target/release/qsls
[ -x "$QSLS" ] || { echo "build qsls first: make build" >&2; exit 1; }
command -v slurmctld >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge
HOST=$(hostname -s)
CPUS=$(nproc)
ETC=/etc/slurm
STATE=/var/spool/slurm-qsls
mkdir -p "$ETC" "$STATE/ctld" "$STATE/d" /var/log/slurm /run/munge /var/lib/munge /var/log/munge /etc/munge
[ -s /etc/munge/munge.key ] || mungekey --create --keyfile /etc/munge/munge.key
chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge 2>/dev/null || true
chmod 0700 /etc/munge; chmod 0400 /etc/munge/munge.key
munged --force
cat > "$ETC/slurm.conf" <<CONF
ClusterName=qsls-local
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ReturnToService=2
NodeName=$HOST CPUs=$CPUS State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld
slurmd
stop() { kill "$(cat $STATE/slurmd.pid)" "$(cat $STATE/slurmctld.pid)" 2>/dev/null || true; pkill -x munged || true; }
trap stop EXIT
for _ in $(seq 30); do sinfo -h -o %T 2>/dev/null | grep -qE "idle|mixed" && break; sleep 1; done
sinfo
rm -rf "$OUT"; mkdir -p "$OUT"
JOB=$(cd "$OUT" && OUT="$OUT" QSLS="$QSLS" SCENARIO=sim-lissajous RUNS=40 \
      SWEEP_ARGS="--set duration_s=10 --set window_s=[5,10]" \
      sbatch --parsable --array=0-3 --cpus-per-task=1 "$OLDPWD/scripts/sweep-array.sbatch")
echo "submitted job array $JOB (4 tasks)"
for _ in $(seq 300); do
  [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
  sleep 1
done
sacct -j "$JOB" 2>/dev/null || true
cat "$OUT"/qsls-sweep-*.log
ls "$OUT"
"$QSLS" sweep-merge "$OUT"
