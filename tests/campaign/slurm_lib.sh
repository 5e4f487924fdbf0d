# A private single-node Slurm cluster for a test (sourced after tests/integration/lib.sh):
# munged with its own key and socket, slurmctld and slurmd from a slurm.conf under $WORK/slurm
# (one node "localhost" with the CPUs and memory `slurmd -C` reports, proctrack/linuxproc,
# task/none, no accounting, spool and state in the temp dir, ports of its own), no systemd.
# start_slurm_cluster starts it and waits until the node is idle; the daemons are stopped at
# exit (add_cleanup), also when the test fails. Clients find it through SLURM_CONF.
# SLURM_MAX_ARRAY_SIZE (default 1001) lowers the cluster's MaxArraySize for packing tests.

slurm_require() {
  local missing=""
  for b in munged munge slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
    command -v "$b" >/dev/null 2>&1 || missing="$missing $b"
  done
  [ -z "$missing" ] || fail "Slurm or munge missing:$missing (deploy/install-deps.sh installs slurmctld slurmd slurm-client munge)"
}

# Two free TCP ports on 127.0.0.1 (bound and released; slurmctld and slurmd take them at once).
free_ports() {
  python3 - <<'PY'
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in ss))
for s in ss: s.close()
PY
}

stop_slurm_cluster() {
  # This cluster's jobs first (slurmd ends their processes), then the daemons, by their pids.
  if [ -n "${SLURM_CONF:-}" ] && [ -s "$SLURM_DIR/slurmctld.pid" ]; then
    local jobs
    jobs=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
    if [ -n "$jobs" ]; then
      scancel $jobs 2>/dev/null || true
      for _ in $(seq 50); do [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break; sleep 0.2; done
    fi
  fi
  for f in slurmd slurmctld munged; do
    local pf="$SLURM_DIR/$f.pid"
    if [ -s "$pf" ]; then
      local p
      p=$(cat "$pf")
      kill "$p" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$p" 2>/dev/null || true
    fi
  done
}

start_slurm_cluster() {
  slurm_require
  SLURM_DIR="$WORK/slurm"
  mkdir -p "$SLURM_DIR"/{state,spool,munge}
  chmod 700 "$SLURM_DIR/munge"
  add_cleanup stop_slurm_cluster
  # munge: a fresh key and a socket of this test's.
  dd if=/dev/urandom of="$SLURM_DIR/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$SLURM_DIR/munge/munge.key"
  MUNGE_SOCKET="$SLURM_DIR/munge/munge.socket"
  munged --force --key-file="$SLURM_DIR/munge/munge.key" --socket="$MUNGE_SOCKET" \
    --pid-file="$SLURM_DIR/munged.pid" --log-file="$SLURM_DIR/munged.log" --seed-file="$SLURM_DIR/munge/seed" \
    || { cat "$SLURM_DIR/munged.log" 2>/dev/null; fail "munged did not start"; }
  munge -S "$MUNGE_SOCKET" -n | unmunge -S "$MUNGE_SOCKET" >/dev/null || fail "munge does not work with its own socket"

  local hw cpus mem ports
  hw=$(slurmd -C | head -1)
  cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$hw")
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$hw")
  read -r CTLD_PORT SLURMD_PORT <<<"$(free_ports)"
  export SLURM_CONF="$SLURM_DIR/slurm.conf"
  cat > "$SLURM_CONF" <<EOF
ClusterName=tandemtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/slurmctld.log
SlurmdLogFile=$SLURM_DIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MaxArraySize=${SLURM_MAX_ARRAY_SIZE:-1001}
SchedulerParameters=defer_batch=0
MessageTimeout=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld -f "$SLURM_CONF" -i || { cat "$SLURM_DIR/slurmctld.log"; fail "slurmctld did not start"; }
  slurmd -f "$SLURM_CONF" -N localhost || { cat "$SLURM_DIR/slurmd.log"; fail "slurmd did not start"; }
  for _ in $(seq 100); do
    if sinfo -h -N -o '%t' 2>/dev/null | grep -qx idle; then
      echo "slurm: cluster up (node localhost, $cpus CPUs, ${mem} MB, MaxArraySize ${SLURM_MAX_ARRAY_SIZE:-1001}, ports $CTLD_PORT/$SLURMD_PORT)"
      return 0
    fi
    sleep 0.2
  done
  sinfo -N 2>&1 || true
  tail -20 "$SLURM_DIR/slurmctld.log" "$SLURM_DIR/slurmd.log" || true
  fail "the Slurm node did not become idle"
}

# wait_jobs TIMEOUT_S JOBID...: until none of the jobs is in the queue.
wait_jobs() {
  local t=$1
  shift
  local ids
  ids=$(IFS=,; echo "$*")
  for _ in $(seq $((t * 5))); do
    [ -z "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  squeue 2>&1 || true
  fail "jobs $ids still queued after $t s"
}
