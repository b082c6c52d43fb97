# A one-node Slurm cluster on this machine for the tests: munged with a key made here, slurmctld and slurmd
# with a configuration in a folder of the caller's, all on their own socket, ports and spool folders, so
# that nothing of the machine's own Slurm or munge setup is read or changed. Source it, then:
#   start_one_node_cluster FOLDER    exports SLURM_CONF; returns 1 (with the reason on stderr) when the
#                                    daemons are missing or do not come up
#   stop_one_node_cluster            ends the daemons started by start_one_node_cluster
# The daemons run as the calling user (root in CI): SlurmUser and SlurmdUser are that user.

cluster_pids=()

stop_one_node_cluster() {
  local pid
  for pid in "${cluster_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${cluster_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  cluster_pids=()
}

# A free TCP port on loopback, from the kernel.
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

start_one_node_cluster() {
  local folder=$1 tool
  for tool in munged slurmctld slurmd sbatch squeue sinfo; do
    command -v "$tool" >/dev/null || { echo "one_node_cluster: $tool not installed (scripts/install_deps.sh)" >&2; return 1; }
  done
  mkdir -p "$folder"/{munge,state,log} "$folder/spool/$(hostname -s)"
  chmod 0700 "$folder/munge"
  # munged refuses a key that others can read; 1 KiB of random bytes as mungekey(8) makes.
  head -c 1024 /dev/urandom >"$folder/munge/munge.key"
  chmod 0400 "$folder/munge/munge.key"
  local socket=$folder/munge/munge.socket
  munged --force --socket="$socket" --key-file="$folder/munge/munge.key" --pid-file="$folder/munge/munged.pid" \
    --log-file="$folder/log/munged.log" --seed-file="$folder/munge/munged.seed" || {
    echo "one_node_cluster: munged did not start ($folder/log/munged.log)" >&2; return 1; }
  cluster_pids+=("$(cat "$folder/munge/munged.pid")")

  local user node cpus memory
  user=$(id -un)
  node=$(hostname -s)
  cpus=$(nproc --all)  # not nproc: it counts OMP_NUM_THREADS, which the tests set to 1
  memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
  cat >"$folder/slurm.conf" <<CONF
ClusterName=colmapx-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$folder/state
SlurmdSpoolDir=$folder/spool/%n
SlurmctldPidFile=$folder/slurmctld.pid
SlurmdPidFile=$folder/slurmd.pid
SlurmctldLogFile=$folder/log/slurmctld.log
SlurmdLogFile=$folder/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=60 State=UP
CONF
  export SLURM_CONF=$folder/slurm.conf
  slurmctld -f "$SLURM_CONF" -i || { echo "one_node_cluster: slurmctld did not start ($folder/log/slurmctld.log)" >&2; return 1; }
  for _ in $(seq 50); do [[ -s $folder/slurmctld.pid ]] && break; sleep 0.1; done
  cluster_pids+=("$(cat "$folder/slurmctld.pid")")
  slurmd -f "$SLURM_CONF" || { echo "one_node_cluster: slurmd did not start ($folder/log/slurmd.log)" >&2; return 1; }
  for _ in $(seq 50); do [[ -s $folder/slurmd.pid ]] && break; sleep 0.1; done
  cluster_pids+=("$(cat "$folder/slurmd.pid")")
  local state
  for _ in $(seq 300); do
    state=$(sinfo --noheader --format=%t 2>/dev/null | head -1)
    [[ $state == idle* ]] && return 0
    sleep 0.2
  done
  echo "one_node_cluster: the node did not become idle (state '${state:-none}'; $folder/log/)" >&2
  return 1
}
