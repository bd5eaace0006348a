#!/usr/bin/env bash
# Boots a throw-away single-node Slurm (munged, slurmctld, slurmd; Debian packages from
# scripts/setup.sh) in a temporary folder, as the current user, without systemd; submits a small
# sweep as an array of 4 shards plus the dependent merge job (submit.sh); waits; and checks that
# the merged run equals an unsharded run of the same experiment: every trial's deterministic
# fields and the summary without its wall-clock fields (compare_runs.py). Stops the daemons it
# started (by their pid files) and removes the folder.
#
#   scripts/slurm/selftest.sh RMPBENCH_BINARY EXPERIMENT.json
#
# Exit 0: equal; 1: different or a job failed; 77: skipped, with one line saying why (only
# where the daemons cannot be started here: packages missing, munged or slurmd refusing).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
BIN="$(realpath "${1:?usage: $0 RMPBENCH EXPERIMENT}")"
EXP="$(realpath "${2:?usage: $0 RMPBENCH EXPERIMENT}")"
N=4
PY=/usr/bin/python3
skip() { echo "SKIP: slurm selftest: $*"; exit 77; }
fail() { echo "FAIL: slurm selftest: $*" >&2; exit 1; }

for b in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] ||
    skip "'$b' is not installed (bash scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
done
export PATH="$PATH:/usr/sbin"

T="$(mktemp -d /tmp/rmpbench-slurm.XXXXXX)"
chmod 700 "$T"
cleanup() {
  for pid_file in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munged.pid"; do
    [ -s "$pid_file" ] || continue
    pid=$(cat "$pid_file")
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  if [ "${KEEP_SLURM_TMP:-0}" = 1 ]; then echo "kept $T"; else rm -rf "$T"; fi
}
trap cleanup EXIT
logs() { for f in "$T"/*.log "$T"/out/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 20 "$f"; }; done; }

# munge: a key of our own, a socket in the folder.
mkdir -p "$T/munge"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
SOCK="$T/munge/munge.socket"
munged --key-file="$T/munge/munge.key" --socket="$SOCK" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munge/munge.seed" --num-threads=2 --force \
  >"$T/munged.out" 2>&1 || skip "munged did not start: $(tail -n 1 "$T/munged.out" "$T/munged.log" 2>/dev/null | tr '\n' ' ')"
for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.1; done
[ -S "$SOCK" ] || skip "munged made no socket: $(tail -n 1 "$T/munged.log" 2>/dev/null)"

# Slurm: one node (this host, 127.0.0.1), free ports, every file under $T.
HOST="$(hostname -s)"
USER_NAME="$(id -un)"
CPUS="$(nproc)"
port() { $PY -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
CTLD_PORT=$(port); SLURMD_PORT=$(port)
mkdir -p "$T/state" "$T/spool"
cat >"$T/slurm.conf" <<EOF
ClusterName=rmpbtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=$USER_NAME
SlurmdUser=$USER_NAME
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$SLURM_CONF" -i >"$T/slurmctld.out" 2>&1 ||
  skip "slurmctld did not start: $(tail -n 2 "$T/slurmctld.out" "$T/slurmctld.log" 2>/dev/null | tr '\n' ' ')"
slurmd -f "$SLURM_CONF" -N "$HOST" >"$T/slurmd.out" 2>&1 ||
  skip "slurmd did not start: $(tail -n 2 "$T/slurmd.out" "$T/slurmd.log" 2>/dev/null | tr '\n' ' ')"
up=0
for _ in $(seq 150); do
  state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null | head -n 1)
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.2
done
[ $up = 1 ] || { logs; skip "the node did not come up (state '${state:-none}'; slurmd as $USER_NAME may need root)"; }
echo "slurm up: node $HOST ($CPUS CPUs), ports $CTLD_PORT/$SLURMD_PORT, in $T"

# The unsharded run to compare with (outside Slurm).
"$BIN" run "$EXP" -o "$T/whole" --threads 1 --quiet >/dev/null || fail "unsharded run failed"

read -r ARRAY MERGE < <(RMPBENCH="$BIN" "$here/submit.sh" "$EXP" "$T/out" "$N" -c 1) ||
  fail "submit.sh failed"
[ -n "${MERGE:-}" ] || fail "submit.sh printed no job ids"
echo "submitted array $ARRAY (4 shards) and merge $MERGE (afterok:$ARRAY)"
done=0
for _ in $(seq 600); do  # at most 10 minutes
  if [ -z "$(squeue -h -j "$ARRAY,$MERGE" -o %i 2>/dev/null)" ]; then done=1; break; fi
  sleep 1
done
[ $done = 1 ] || { logs; fail "jobs still queued or running after 10 minutes"; }
# Every job must have completed (the merge ran only after the whole array succeeded).
states=$(scontrol -o show job "$MERGE" 2>/dev/null | grep -o 'JobState=[A-Z_]*')
[ "$states" = "JobState=COMPLETED" ] || { logs; fail "merge job: ${states:-unknown state}"; }
for k in $(seq 1 $N); do
  [ -f "$T/out/shard-$k/summary.json" ] || { logs; fail "shard $k wrote no summary"; }
done
$PY "$here/compare_runs.py" "$T/whole" "$T/out/merged" || { logs; fail "merged run differs from the unsharded run"; }
echo "PASS: 4 Slurm shards merged equal the unsharded run"
