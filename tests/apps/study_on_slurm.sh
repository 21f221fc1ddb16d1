#!/usr/bin/env bash
# A three-recording study through workflow/Snakefile on a real Slurm, and through
# workflow/submit_study_array's sbatch --array, each compared with `a4d study run` on this machine
# (scripts/compare_runs: byte for byte but timing). The cluster is started here and only here, as
# ../shared/docs/local-slurm.md describes — munged as user munge with a generated key and a socket
# of its own, slurmctld and slurmd for this one node, state under a temporary folder, free ports —
# and every daemon started is stopped by its pid at the end, whatever happens.
#   tests/apps/study_on_slurm.sh A4D SOURCE_DIR
set -euo pipefail
a4d=$1 source=$2
export A4D_VALIDATION=1

if (( EUID != 0 )); then
    echo "SKIP: a local Slurm here runs its daemons as root and munged as user munge (run as root, as CI does)"
    exit 77
fi
for tool in snakemake sbatch slurmctld slurmd munged mungekey; do
    command -v "$tool" > /dev/null || { echo "FAIL: $tool not found: scripts/setup installs snakemake, slurm-wlm and munge"; exit 1; }
done

work=$(mktemp -d /tmp/a4d_slurm.XXXXXX)
chmod 755 "$work"
pids=()
stop_daemons() {
    for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
        [ -f "$pid_file" ] && kill "$(cat "$pid_file")" 2> /dev/null || true
    done
    for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
    sleep 1
    rm -rf "$work"
}
trap stop_daemons EXIT

# The study: three 3 s recordings, two participants, two conditions.
for seed in 1 2 3; do "$a4d" synth --scenario field --duration 3 --size 640x360 --seed $seed --quiet --out "$work/rec$seed" > /dev/null; done
python3 - "$work" << 'PY'
import json, sys
work = sys.argv[1]
pose = lambda n: open(f"{work}/rec{n}/truth/initial_pose.txt").read().strip()
study = {"name": "slurm-test", "map": "rec1/map.glb", "objects": "rec1/objects.json", "options": {"no-overlay": True},
         "resources": {"threads": 1, "memory_mb": 1500},
         "participants": [
             {"id": "P01", "labels": {"condition": "A"}, "recordings": [{"id": "s1", "folder": "rec1", "initial_pose": pose(1)},
                                                                       {"id": "s2", "folder": "rec2", "initial_pose": pose(2)}]},
             {"id": "P02", "labels": {"condition": "B"}, "recordings": [{"id": "s1", "folder": "rec3", "initial_pose": pose(3)}]}]}
json.dump(study, open(f"{work}/study.json", "w"), indent=2)
PY
start=$(date +%s)
"$a4d" study run "$work/study.json" --out "$work/local" --quiet
echo "a4d study run: $(( $(date +%s) - start )) s"

# munge: its own key, socket and pid file, run as user munge.
mkdir -p "$work/munge"
mungekey --create --keyfile="$work/munge/munge.key"
chown -R munge:munge "$work/munge"
chmod 700 "$work/munge"
chmod 400 "$work/munge/munge.key"
su -s /bin/sh munge -c "/usr/sbin/munged --force --key-file=$work/munge/munge.key --socket=$work/munge/munge.socket \
    --pid-file=$work/munge/munged.pid --log-file=$work/munge/munged.log --seed-file=$work/munge/munged.seed"
for _ in $(seq 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done

# Slurm: one node, this machine, on two free ports.
read -r ctld_port d_port < <(python3 -c '
import socket
ports = []
for _ in range(2):
    s = socket.socket(); s.bind(("", 0)); ports.append(s.getsockname()[1]); s.close()
print(*ports)')
host=$(hostname -s)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
mkdir -p "$work/state" "$work/spool" "$work/log"
cat > "$work/slurm.conf" << CONF
ClusterName=a4dtest
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/ctld.log
SlurmdLogFile=$work/log/d.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$(nproc) RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld
slurmd
for _ in $(seq 100); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle || { echo "FAIL: the local node never became idle"; cat "$work/log/"*.log; exit 1; }

# Snakemake on Slurm, from a folder of its own (its .snakemake/ stays out of the outputs).
mkdir -p "$work/snakemake"
start=$(date +%s)
(cd "$work/snakemake" && snakemake -s "$source/workflow/Snakefile" --profile "$source/workflow/slurm" \
    --config study="$work/study.json" out="$work/slurm" a4d="$a4d" --latency-wait 5 --quiet) \
    || { echo "FAIL: snakemake on Slurm"; cat "$work/snakemake/.snakemake/"slurm-*.log "$work/log/"*.log 2> /dev/null | tail -50; exit 1; }
jobs=$(ls "$work/snakemake/.snakemake/"slurm-*.log | wc -l)
echo "snakemake on slurm: $jobs sbatch jobs, $(( $(date +%s) - start )) s"
[ "$jobs" -eq 4 ] || { echo "FAIL: $jobs Slurm jobs, expected 4 (three recordings, one aggregate)"; exit 1; }
"$source/scripts/compare_runs" "$work/local" "$work/slurm"

# The plain sbatch --array script, waited for through squeue.
start=$(date +%s)
A4D=$a4d "$source/workflow/submit_study_array" "$work/study.json" "$work/array"
for _ in $(seq 600); do [ -z "$(squeue -h)" ] && break; sleep 0.5; done
[ -z "$(squeue -h)" ] || { echo "FAIL: array jobs still queued"; squeue; exit 1; }
echo "sbatch --array: $(( $(date +%s) - start )) s"
# Every a4d the jobs ran had the validation layer on (A4D_VALIDATION travels with sbatch's
# environment), and it was silent.
validation_silent() {
    local lines
    lines=$(cat "$@" | grep "\[validation\]" || true)
    [ "$(grep -c . <<< "$lines")" -ge 3 ] || { echo "FAIL: fewer than three validation reports in $*"; exit 1; }
    if grep -v "^\[validation\] 0 errors, 0 warnings$" <<< "$lines"; then echo "FAIL: validation messages in $*"; exit 1; fi
}
validation_silent "$work/snakemake/.snakemake/"slurm-*.log
validation_silent "$work/array/slurm_logs/"*.log
mv "$work/array/slurm_logs" "$work/array_logs"  # the array's logs are not outputs of the study
"$source/scripts/compare_runs" "$work/local" "$work/array"
echo "PASS"
