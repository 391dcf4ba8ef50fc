#!/usr/bin/env bash
# A real single-node SLURM cluster on localhost, for CI and local testing of `colony sweep slurm`.
#
#   scripts/slurm-local.sh install   # apt-get slurm-wlm + munge from Debian (needs root)
#   scripts/slurm-local.sh start     # munged + slurmctld + slurmd on localhost, waits until the node is idle
#   scripts/slurm-local.sh stop      # shuts the daemons down (only the ones whose pid files we wrote)
#   scripts/slurm-local.sh status    # prints what is up
#
# Machines without systemd: daemons are started directly, never through service managers.
# Facts this relies on (issue 6): munged runs as the munge user with /run/munge and /etc/munge/munge.key;
# SlurmctldHost=localhost, NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc), slurmd -N localhost;
# proctrack/linuxproc, task/none, SlurmUser=root, no accounting storage (no sacct: use squeue/scontrol),
# MailProg=/bin/true. Every wait is bounded (SLURM_LOCAL_TIMEOUT seconds, default 60).
set -euo pipefail

TIMEOUT="${SLURM_LOCAL_TIMEOUT:-60}"
CONF_DIR=/etc/slurm
CONF="$CONF_DIR/slurm.conf"
STATE=/var/spool/slurmctld
SPOOL=/var/spool/slurmd
LOGDIR=/var/log/slurm
CTLD_PID=/run/slurmctld.pid
SLURMD_PID=/run/slurmd.pid
MUNGE_PID=/run/munge/munged.pid

log() { echo "[slurm-local] $*" >&2; }
die() { log "error: $*"; exit 1; }

# wait_for DESCRIPTION COMMAND...: polls COMMAND every 0.5 s until it succeeds or TIMEOUT passes.
wait_for() {
    local what="$1"; shift
    local deadline=$(( $(date +%s) + TIMEOUT ))
    until "$@" >/dev/null 2>&1; do
        if (( $(date +%s) >= deadline )); then
            die "timed out after ${TIMEOUT}s waiting for $what"
        fi
        sleep 0.5
    done
}

pid_alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

install_slurm() {
    [[ $(id -u) -eq 0 ]] || die "install needs root"
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
        && command -v sbatch >/dev/null; then
        log "slurm already installed: $(slurmctld -V)"
        return 0
    fi
    # Keep package scripts from starting daemons themselves (no init system here); only if nobody else set a policy.
    local policy=/usr/sbin/policy-rc.d created_policy=0
    if [[ ! -e $policy ]]; then
        printf '#!/bin/sh\nexit 101\n' >"$policy"; chmod +x "$policy"; created_policy=1
    fi
    log "apt-get install slurm-wlm munge"
    local rc=0
    {
        timeout 300 apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq --no-install-recommends \
            slurm-wlm slurm-client munge
    } || rc=$?
    (( created_policy )) && rm -f "$policy"
    (( rc == 0 )) || die "apt-get failed (exit $rc)"
    log "installed: $(slurmctld -V)"
}

write_conf() {
    local cpus mem_mb
    cpus=$(nproc)
    # Advertise 90% of physical memory so slurmd's own check (configured <= real) always passes.
    mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
    mkdir -p "$CONF_DIR" "$STATE" "$SPOOL" "$LOGDIR"
    cat >"$CONF" <<EOF
# Written by scripts/slurm-local.sh: single-node cluster on localhost for tests.
ClusterName=colony-local
SlurmctldHost=localhost
SlurmUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
StateSaveLocation=$STATE
SlurmdSpoolDir=$SPOOL
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$LOGDIR/slurmctld.log
SlurmdLogFile=$LOGDIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
ReturnToService=2
# Consumable CPUs, so array tasks share the node instead of taking it whole (select/linear).
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=10
Waittime=0
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
    log "wrote $CONF (CPUs=$cpus RealMemory=${mem_mb}M)"
}

start_munge() {
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        log "munged already answering"
        return 0
    fi
    mkdir -p /run/munge /etc/munge /var/lib/munge /var/log/munge
    if [[ ! -s /etc/munge/munge.key ]]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    chown munge:munge /run/munge /etc/munge /etc/munge/munge.key /var/lib/munge /var/log/munge
    chmod 0700 /etc/munge; chmod 0400 /etc/munge/munge.key; chmod 0755 /run/munge
    runuser -u munge -- /usr/sbin/munged
    wait_for "munged" bash -c 'munge -n | unmunge'
    log "munged up (pid $(cat $MUNGE_PID 2>/dev/null || echo '?'))"
}

node_idle() { [[ "$(sinfo -h -n localhost -o %T 2>/dev/null)" =~ ^(idle|mixed|allocated) ]]; }

start_slurm() {
    [[ $(id -u) -eq 0 ]] || die "start needs root"
    command -v slurmctld >/dev/null || die "slurm is not installed: run '$0 install' first"
    if pid_alive "$CTLD_PID" && pid_alive "$SLURMD_PID" && node_idle; then
        log "already running"
        return 0
    fi
    write_conf
    start_munge
    pid_alive "$CTLD_PID" || slurmctld -c      # -c: fresh state, no jobs left from an earlier run
    wait_for "slurmctld" scontrol ping
    pid_alive "$SLURMD_PID" || slurmd -N localhost
    wait_for "node localhost to become idle" node_idle
    # A node that was DOWN in saved state (e.g. after an unclean stop) is put back into service.
    log "up: $(sinfo -h -o '%P %D %T %c' | head -1)"
}

stop_pid() {
    local name="$1" file="$2"
    pid_alive "$file" || return 0
    local pid; pid=$(cat "$file")
    kill -TERM "$pid" 2>/dev/null || true
    local deadline=$(( $(date +%s) + TIMEOUT ))
    while kill -0 "$pid" 2>/dev/null; do
        if (( $(date +%s) >= deadline )); then
            log "$name (pid $pid) ignored SIGTERM for ${TIMEOUT}s: SIGKILL"
            kill -KILL "$pid" 2>/dev/null || true
            break
        fi
        sleep 0.2
    done
    log "stopped $name (pid $pid)"
}

stop_slurm() {
    # Cancel what is left so slurmd does not wait on job steps, then stop daemons by their pid files.
    if command -v scancel >/dev/null && pid_alive "$CTLD_PID"; then
        timeout 10 scancel --user=root 2>/dev/null || true
    fi
    stop_pid slurmd "$SLURMD_PID"
    stop_pid slurmctld "$CTLD_PID"
    stop_pid munged "$MUNGE_PID"
}

status_slurm() {
    local up=0
    for p in munged:$MUNGE_PID slurmctld:$CTLD_PID slurmd:$SLURMD_PID; do
        if pid_alive "${p#*:}"; then echo "${p%%:*}: running (pid $(cat "${p#*:}"))"; else echo "${p%%:*}: stopped"; up=1; fi
    done
    (( up == 0 )) && sinfo 2>/dev/null || true
    return $up
}

case "${1:-}" in
    install) install_slurm ;;
    start) start_slurm ;;
    stop) stop_slurm ;;
    status) status_slurm ;;
    *) echo "usage: $0 {install|start|stop|status}" >&2; exit 2 ;;
esac
