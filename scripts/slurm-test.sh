#!/usr/bin/env bash
# A study on real Slurm, end to end, on this one machine: installs Debian's slurm-wlm and munge
# if missing, starts munged, slurmctld and slurmd as a one-node cluster, submits the quick tiny
# study as a job array (at most 2 tasks at once) with `wgsph slurm --submit`, waits for the
# collect job, and compares its CSV with a single-process `wgsph study --quick` (the same rows,
# errors to the bit; wall times aside). Needs root (it writes /etc/slurm and starts daemons).
# .ci/run runs it only when asked: WGSPH_SLURM_TEST=1.
#
#   bash scripts/slurm-test.sh [OUT]     (default OUT: out/slurm-test)
set -euo pipefail
cd "$(dirname "$0")/.."
out="$(realpath -m "${1:-out/slurm-test}")"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-test: installing slurm-wlm munge" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
cargo build --release --quiet
wgsph="$(realpath target/release/wgsph)"

# munge: a key, and the daemon as its own user.
if [ ! -s /etc/munge/munge.key ]; then
  mungekey --create --force
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key
mkdir -p /run/munge && chown munge:munge /run/munge
pgrep -x munged >/dev/null || runuser -u munge -- /usr/sbin/munged

# A one-node cluster: this machine's cores, no accounting database (job completions go to a
# text file instead).
node="$(hostname -s)"
cpus="$(nproc)"
memory="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat > /etc/slurm/slurm.conf <<EOF
ClusterName=wgsph-test
SlurmctldHost=${node}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=/var/log/slurm/jobcomp.log
MpiDefault=none
NodeName=${node} CPUs=${cpus} RealMemory=${memory} State=UNKNOWN
PartitionName=test Nodes=${node} Default=YES MaxTime=INFINITE State=UP
EOF
pgrep -x slurmctld >/dev/null || slurmctld
pgrep -x slurmd >/dev/null || slurmd
for _ in $(seq 60); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE 'idle|mixed|alloc' && break
  sleep 1
done
sinfo

# Seconds since a `date +%s.%N` stamp.
since() { python3 -c "import sys, time; print(round(time.time() - float(sys.argv[1]), 1))" "$1"; }

rm -rf "$out"
mkdir -p "$out"
start=$(date +%s.%N)
"$wgsph" study tests/studies/tiny.toml --quick --out "$out/single" > "$out/single.log" 2>&1
single_s=$(since "$start")
start=$(date +%s.%N)
submitted="$("$wgsph" slurm tests/studies/tiny.toml --quick --out "$out/array" \
  --gpus-per-task 0 --max-parallel 2 --partition test --submit)"
echo "$submitted"
array_job="$(echo "$submitted" | sed -n 's/.*array job \([0-9]*\).*/\1/p')"
collect_job="$(echo "$submitted" | sed -n 's/.*collect job \([0-9]*\).*/\1/p')"
# The queue while it runs: at most two tasks at once.
while squeue -h -j "$array_job,$collect_job" 2>/dev/null | grep -q .; do
  squeue -j "$array_job,$collect_job" -o '%.12i %.20j %.8T %.10M %R' | tee -a "$out/squeue.log"
  sleep 5
done
array_s=$(since "$start")
grep -E "ArrayJobId=${array_job} |JobId=${collect_job} " /var/log/slurm/jobcomp.log | tee "$out/jobcomp.log"
runs_s=$(python3 -c "import csv,sys; print(round(sum(float(r['wall_s']) for r in csv.DictReader(open(sys.argv[1]))), 1))" "$out/single/tiny.csv")
tasks=$(grep -c "ArrayJobId=${array_job} " "$out/jobcomp.log")
echo "single process: ${single_s} s (its runs' own wall times: ${runs_s} s); array of ${tasks} tasks, 2 at once, submitted to collected: ${array_s} s" | tee "$out/overhead.txt"

strip() {
  # The CSV without its wall-time column and the notes that time things.
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
wall, notes = rows[0].index("wall_s"), rows[0].index("notes")
for row in rows:
    row[notes] = ";".join(n for n in row[notes].split(";") if not n.split("=")[0].endswith("_seconds"))
    del row[wall]
    print(",".join(row))
PY
}
if diff <(strip "$out/single/tiny.csv") <(strip "$out/array/tiny.csv"); then
  echo "slurm-test: the array's collected CSV has the single process's rows"
else
  echo "slurm-test: the collected CSV differs from the single process's" >&2
  exit 1
fi
for point in "$out"/single/runs/*/point.json; do
  key="$(basename "$(dirname "$point")")"
  python3 - "$point" "$out/array/runs/$key/point.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert [e["bits"] for e in a["errors"]] == [e["bits"] for e in b["errors"]], sys.argv[1]
PY
done
echo "slurm-test: errors bit-equal for every run"
