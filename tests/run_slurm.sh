#!/usr/bin/env bash
# A study as a Slurm job array on a real single-node Slurm started here: munged with a fresh
# key, slurmctld and slurmd with this machine as the one node, the parts as a job array (one CPU
# each, examples/slurm/study-array.sbatch) and the merge as a job that depends on it
# (--dependency=afterok); the merged tables and page must equal a single process's (wall times
# masked). The daemons this script started are stopped by their pid files, always.
# Skipped (exit 77) unless run as root with slurm-wlm and munge installed (.ci/setup.sh test).
# Usage: run_slurm.sh SIMCAR STUDY.json WORK_DIR SOURCE_DIR
set -euo pipefail
simcar=$(realpath "$1") study=$(realpath "$2") work=$(realpath -m "$3") src=$(realpath "$4")
skip() {
  echo "SKIPPED: $*"
  exit 77
}
[[ $(id -u) -eq 0 ]] || skip "the Slurm test runs munged, slurmctld and slurmd, which needs root"
PATH=$PATH:/usr/sbin:/sbin
for tool in munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (apt-get install slurm-wlm munge)"
done

rm -rf "$work" && mkdir -p "$work"
# the daemons' files in a short private folder (a socket's path is limited to 108 bytes)
tmp=$(mktemp -d /tmp/simcar-slurm.XXXXXX)
chmod 700 "$tmp"
stop() {
  for d in slurmd slurmctld munged; do
    [[ -s "$tmp/$d.pid" ]] || continue
    pid=$(cat "$tmp/$d.pid")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap stop EXIT
logs() {
  for f in "$tmp"/*.log "$work"/*.out; do [[ -f "$f" ]] && { echo "== $f"; tail -n 30 "$f"; }; done
}

dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed"
for _ in $(seq 50); do [[ -S "$tmp/munge.socket" ]] && break; sleep 0.1; done

host=$(hostname -s)
# the node as slurmd sees it (CPUs, sockets, cores, threads), with less memory than it has
node=$(slurmd -C | head -n 1 | sed -e 's/RealMemory=[0-9]*/RealMemory=500/')
ports=$((20000 + $$ % 20000))
cat >"$tmp/slurm.conf" <<CONF
ClusterName=simcartest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge.socket
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
$node State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" || { logs; exit 1; }
slurmd -f "$SLURM_CONF" || { logs; exit 1; }
for _ in $(seq 100); do
  [[ "$(sinfo -h -o %t 2>/dev/null)" == idle ]] && break
  sleep 0.2
done
[[ "$(sinfo -h -o %t)" == idle ]] || { echo "the node did not come up"; sinfo; logs; exit 1; }
echo "slurm: $(sinfo -h -o '%P %D %c %t') on $host"

# one process, then the same study as 4 parts in a job array and a merge after it
"$simcar" study "$study" --out "$work/single" --jobs 2 >/dev/null || true
env="ALL,STUDY=$study,OUT=$work/slurm,SHARDS=4,SIMCAR=$simcar"
array=$(sbatch --parsable --chdir="$work" --array=1-4 --export="$env" --output="$work/part-%a.out" \
  "$src/examples/slurm/study-array.sbatch")
array=${array%%;*}
rc=0
sbatch --wait --chdir="$work" --dependency=afterok:"$array" --export="$env" --output="$work/merge.out" \
  "$src/examples/slurm/study-merge.sbatch" >/dev/null || rc=$?
# the study has one run that fails (its scenario does not load): the merge exits 4, as one process does
[[ $rc -eq 4 ]] || { echo "the merge job ended with $rc, not 4"; logs; exit 1; }
for k in 1 2 3 4; do grep -q "part $k of 4" "$work/part-$k.out" || { echo "part $k did not finish"; logs; exit 1; }; done
grep -q "merged 4 parts" "$work/merge.out"
bash "$src/tests/compare_study_outputs.sh" "$work/single" "$work/slurm"
echo "slurm: 4 array tasks and the merge give the single process's results"
