#!/usr/bin/env bash
# A one-node Slurm cluster on 127.0.0.1 for testing the job-array workflow (no systemd needed).
#
#   bash scripts/slurm_local.sh up      # as root: install slurm-wlm + munge if missing, start
#                                       # munged, slurmctld and slurmd, wait for the node to be idle
#   bash scripts/slurm_local.sh status  # exit 0 when the cluster started by `up` answers
#   bash scripts/slurm_local.sh down    # cancel every job, stop exactly the daemons `up` started,
#                                       # remove what `up` wrote
#
# It can also be sourced (`source scripts/slurm_local.sh`): it then only defines the functions
# slurm_local_up, slurm_local_down and slurm_local_status and the variables below, and leaves
# the caller's shell options alone (each function checks its own failures).
#
# VBISWEEP_SLURM_CPUS=N declares N CPUs on the node instead of what `slurmd -C` finds (the
# node then runs up to N one-CPU tasks at once; SlurmdParameters=config_overrides).
#
# Layout (override the state dir with VBISWEEP_SLURM_STATE):
#   $STATE/{munged,slurmctld,slurmd}.pid   PIDs of the daemons this script started (only those
#                                          are stopped by `down`; a munged that was already
#                                          running is used and left alone)
#   $STATE/log/*.log, $STATE/munge/*.log   daemon logs (printed when a daemon fails to start)
#   $STATE/log/jobcomp.txt                 one line per finished job / array task
#                                          (JobCompType=jobcomp/filetxt), e.g. JobState=COMPLETED
#   /etc/slurm/slurm.conf                  written by `up` (Debian's daemons and clients read it
#                                          there), marked as ours, removed by `down`; a
#                                          slurm.conf this script did not write is never touched
#   /var/spool/slurm-vbisweep/             StateSaveLocation and SlurmdSpoolDir, removed by `down`
#
# Settings that make a one-node test fast and predictable (see slurm.conf below):
#   AuthInfo=cred_expire=5          a requeued job is otherwise held ~120 s before it can start
#   SchedulerParameters=bf_interval=1,sched_interval=1   waiting tasks start within a second
#                                   or so; without sched_interval=1 a requeued task that becomes
#                                   eligible while nothing else changes waits for the 60 s
#                                   main-scheduler pass (backfill skips an unchanged queue)
#   EnforcePartLimits=ALL           a request larger than the node fails at sbatch time instead of
#                                   pending forever
#   DependencyParameters=kill_invalid_depend   a job whose dependency can never be met (e.g.
#                                   afterok on an array with a failed or cancelled task) is
#                                   cancelled instead of pending forever
#   JobCompType=jobcomp/filetxt     each task's final state without accounting (no sacct)
#   MinJobAge=600                   finished jobs stay visible to `scontrol show job` for 10 min

VBISWEEP_SLURM_STATE=${VBISWEEP_SLURM_STATE:-/tmp/vbisweep-slurm}
VBISWEEP_SLURM_CONF=/etc/slurm/slurm.conf
VBISWEEP_SLURM_SPOOL=/var/spool/slurm-vbisweep
VBISWEEP_SLURM_JOBCOMP=$VBISWEEP_SLURM_STATE/log/jobcomp.txt
_SL_MARKER='# written by vbisweep scripts/slurm_local.sh'
_SL_MUNGE_SOCKET=/run/munge/munge.socket.2

_sl_say() { echo "slurm_local: $*" >&2; }
_sl_die() {
    _sl_say "ERROR: $*"
    return 1
}

# PID recorded in $STATE/NAME.pid if that process is alive and runs the expected program.
_sl_pid() {
    local name=$1 pidfile="$VBISWEEP_SLURM_STATE/$1.pid" pid exe
    [[ -s $pidfile ]] || return 1
    pid=$(tr -dc '0-9' <"$pidfile")
    [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || return 1
    exe=$(readlink "/proc/$pid/exe" 2>/dev/null) || return 1
    # Debian installs slurmctld-wlm / slurmd-wlm behind alternatives symlinks.
    [[ $(basename "$exe") == "$name" || $(basename "$exe") == "$name-wlm" ]] || return 1
    echo "$pid"
}

_sl_show_logs() {
    local f
    for f in "$VBISWEEP_SLURM_STATE"/log/*.log "$VBISWEEP_SLURM_STATE"/munge/*.log; do
        [[ -f $f ]] || continue
        echo "----- $f (last 40 lines) -----" >&2
        tail -n 40 "$f" >&2
    done
}

# wait_for SECONDS DESCRIPTION COMMAND...: poll COMMAND every 0.2 s until it succeeds.
_sl_wait_for() {
    local secs=$1 what=$2 deadline
    shift 2
    deadline=$((SECONDS + secs))
    until "$@" >/dev/null 2>&1; do
        if ((SECONDS >= deadline)); then
            _sl_say "timed out after ${secs}s waiting for $what"
            return 1
        fi
        sleep 0.2
    done
}

# wait_daemon NAME SECONDS DESCRIPTION COMMAND...: like _sl_wait_for, but gives up as soon as
# the daemon NAME has exited.
_sl_wait_daemon() {
    local name=$1 secs=$2 what=$3 deadline
    shift 3
    deadline=$((SECONDS + secs))
    until "$@" >/dev/null 2>&1; do
        if ! _sl_pid "$name" >/dev/null; then
            _sl_say "$name exited while waiting for $what"
            return 1
        fi
        if ((SECONDS >= deadline)); then
            _sl_say "timed out after ${secs}s waiting for $what"
            return 1
        fi
        sleep 0.2
    done
}

_sl_munge_ok() { munge -n -S "$_SL_MUNGE_SOCKET" | unmunge -S "$_SL_MUNGE_SOCKET" >/dev/null; }

_sl_install() {
    local missing=() p
    for p in slurm-wlm munge; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' ||
            missing+=("$p")
    done
    ((${#missing[@]} == 0)) && return 0
    _sl_say "installing ${missing[*]} (Debian packages)"
    local t0=$SECONDS
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq || _sl_die "apt-get update failed" || return 1
    apt-get install -y -qq -o Dpkg::Use-Pty=0 slurm-wlm munge >"$VBISWEEP_SLURM_STATE/apt.log" 2>&1 || {
        tail -n 30 "$VBISWEEP_SLURM_STATE/apt.log" >&2
        _sl_die "apt-get install slurm-wlm munge failed"
        return 1
    }
    _sl_say "installed in $((SECONDS - t0))s"
}

_sl_start_munged() {
    if _sl_munge_ok 2>/dev/null; then
        if _sl_pid munged >/dev/null; then return 0; fi
        _sl_say "a munged not started by this script is running; using it (down leaves it alone)"
        rm -f "$VBISWEEP_SLURM_STATE/munged.pid"
        return 0
    fi
    [[ -s /etc/munge/munge.key ]] || {
        _sl_say "no /etc/munge/munge.key: creating one"
        install -d -o munge -g munge -m 0700 /etc/munge || return 1
        runuser -u munge -- mungekey --create --keyfile=/etc/munge/munge.key || return 1
    }
    # No systemd here to create munged's runtime dir (RuntimeDirectory=munge in its unit).
    install -d -o munge -g munge -m 0755 /run/munge || return 1
    install -d -o munge -g munge -m 0700 /var/log/munge || return 1
    install -d -o munge -g munge -m 0711 /var/lib/munge || return 1
    rm -f /run/munge/munged.pid || return 1
    runuser -u munge -- munged --pid-file=/run/munge/munged.pid \
        --log-file="$VBISWEEP_SLURM_STATE/munge/munged.log" ||
        {
            _sl_show_logs
            _sl_die "munged failed to start"
            return 1
        }
    # munged forks: its pid file names the daemon.
    if ! _sl_wait_for 10 "munged's pid file" test -s /run/munge/munged.pid ||
        ! cp /run/munge/munged.pid "$VBISWEEP_SLURM_STATE/munged.pid"; then
        _sl_show_logs
        _sl_die "munged wrote no pid file (/run/munge/munged.pid); stop it by hand"
        return 1
    fi
    _sl_wait_for 10 "munge to answer" _sl_munge_ok || {
        _sl_show_logs
        _sl_die "munged does not answer on $_SL_MUNGE_SOCKET"
        return 1
    }
}

_sl_write_conf() {
    local node line cpus boards sockets cores threads mem
    line=$(slurmd -C) || _sl_die "'slurmd -C' failed" || return 1
    line=${line%%$'\n'*}
    node=$(sed -n 's/.*NodeName=\([^ ]*\).*/\1/p' <<<"$line")
    cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$line")
    boards=$(sed -n 's/.* Boards=\([0-9]*\).*/\1/p' <<<"$line")
    sockets=$(sed -n 's/.* SocketsPerBoard=\([0-9]*\).*/\1/p' <<<"$line")
    cores=$(sed -n 's/.* CoresPerSocket=\([0-9]*\).*/\1/p' <<<"$line")
    threads=$(sed -n 's/.* ThreadsPerCore=\([0-9]*\).*/\1/p' <<<"$line")
    mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$line")
    [[ -n $node && -n $cpus && -n $mem ]] || _sl_die "cannot parse 'slurmd -C': $line" || return 1
    local topo="Boards=${boards:-1} SocketsPerBoard=${sockets:-1} CoresPerSocket=${cores:-$cpus} ThreadsPerCore=${threads:-1}"
    local overrides=''
    if [[ -n ${VBISWEEP_SLURM_CPUS:-} ]]; then
        # More CPUs than the machine has (e.g. to run 4 one-CPU tasks at once on 2 cores).
        [[ $VBISWEEP_SLURM_CPUS =~ ^[1-9][0-9]*$ ]] || _sl_die "VBISWEEP_SLURM_CPUS must be a positive integer" || return 1
        cpus=$VBISWEEP_SLURM_CPUS
        topo="Boards=1 SocketsPerBoard=1 CoresPerSocket=$cpus ThreadsPerCore=1"
        overrides='SlurmdParameters=config_overrides'
    fi
    if [[ -e $VBISWEEP_SLURM_CONF ]] && ! grep -qF "$_SL_MARKER" "$VBISWEEP_SLURM_CONF"; then
        _sl_die "$VBISWEEP_SLURM_CONF exists and was not written by this script; not replacing it"
        return 1
    fi
    install -d -m 0755 /etc/slurm || return 1
    cat >"$VBISWEEP_SLURM_CONF.tmp" <<EOF || return 1
$_SL_MARKER (\`down\` removes it)
ClusterName=vbisweep
SlurmctldHost=$node(127.0.0.1)
SlurmUser=slurm
AuthType=auth/munge
CryptoType=crypto/munge
AuthInfo=cred_expire=5
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
ReturnToService=2
SlurmctldPidFile=$VBISWEEP_SLURM_STATE/slurmctld.pid
SlurmdPidFile=$VBISWEEP_SLURM_STATE/slurmd.pid
StateSaveLocation=$VBISWEEP_SLURM_SPOOL/slurmctld
SlurmdSpoolDir=$VBISWEEP_SLURM_SPOOL/slurmd
SlurmctldLogFile=$VBISWEEP_SLURM_STATE/log/slurmctld.log
SlurmdLogFile=$VBISWEEP_SLURM_STATE/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
EnforcePartLimits=ALL
DependencyParameters=kill_invalid_depend
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$VBISWEEP_SLURM_JOBCOMP
MinJobAge=600
KillWait=5
InactiveLimit=0
$overrides
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$node CPUs=$cpus $topo RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    mv "$VBISWEEP_SLURM_CONF.tmp" "$VBISWEEP_SLURM_CONF" || return 1
    echo "$node" >"$VBISWEEP_SLURM_STATE/node" || return 1
}

_sl_node_idle() {
    local node
    node=$(cat "$VBISWEEP_SLURM_STATE/node")
    [[ $(sinfo -h -n "$node" -o %t 2>/dev/null) == idle ]]
}

_sl_ctld_up() { scontrol ping 2>/dev/null | grep -q 'is UP'; }

# Start DAEMON (slurmctld or slurmd): it forks and writes its pid file into the state dir.
_sl_start_daemon() {
    local name=$1 pid
    shift
    rm -f "$VBISWEEP_SLURM_STATE/$name.pid"
    local rc=0
    "$name" -f "$VBISWEEP_SLURM_CONF" "$@" >>"$VBISWEEP_SLURM_STATE/log/$name.stdout.log" 2>&1 || rc=$?
    if ((rc != 0)); then
        _sl_show_logs
        _sl_die "$name failed to start (exit $rc)"
        return 1
    fi
    _sl_wait_for 15 "$name's pid file" _sl_pid "$name" || {
        _sl_show_logs
        _sl_die "$name did not stay up"
        return 1
    }
    pid=$(_sl_pid "$name")
    _sl_say "$name started (pid $pid)"
}

slurm_local_status() {
    [[ -d $VBISWEEP_SLURM_STATE ]] || return 1
    _sl_pid slurmctld >/dev/null && _sl_pid slurmd >/dev/null && _sl_munge_ok 2>/dev/null &&
        _sl_ctld_up && [[ -s $VBISWEEP_SLURM_STATE/node ]]
}

# Every step checks its own failure: set -e does not act inside a function called with ||.
_sl_up_steps() {
    install -d -m 0755 "$VBISWEEP_SLURM_STATE" || return 1
    _sl_install || return 1
    id slurm >/dev/null 2>&1 || _sl_die "the package did not create the 'slurm' user" || return 1
    id munge >/dev/null 2>&1 || _sl_die "the package did not create the 'munge' user" || return 1
    # slurmctld (SlurmUser=slurm) wants a writable log dir; munged refuses a log file below a
    # directory that neither munge nor root owns: two dirs.
    install -d -o slurm -g slurm -m 0755 "$VBISWEEP_SLURM_STATE/log" || return 1
    install -d -o munge -g munge -m 0755 "$VBISWEEP_SLURM_STATE/munge" || return 1
    rm -rf "$VBISWEEP_SLURM_SPOOL" || return 1
    install -d -m 0755 "$VBISWEEP_SLURM_SPOOL" || return 1
    install -d -o slurm -g slurm -m 0755 "$VBISWEEP_SLURM_SPOOL/slurmctld" || return 1
    install -d -o root -g root -m 0755 "$VBISWEEP_SLURM_SPOOL/slurmd" || return 1

    _sl_start_munged || return 1
    _sl_write_conf || return 1
    # -c: start from a clean state (no jobs from an earlier run); -i: ignore stale state files.
    _sl_start_daemon slurmctld -c -i || return 1
    _sl_wait_daemon slurmctld 30 "slurmctld to answer (scontrol ping)" _sl_ctld_up || {
        _sl_show_logs
        _sl_die "slurmctld does not answer"
        return 1
    }
    _sl_start_daemon slurmd || return 1
    _sl_wait_daemon slurmd 60 "node $(cat "$VBISWEEP_SLURM_STATE/node") to be idle in sinfo" _sl_node_idle || {
        sinfo -N -l >&2 || true
        scontrol show node >&2 || true
        _sl_show_logs
        _sl_die "the node did not become idle"
        return 1
    }
}

slurm_local_up() {
    [[ $(id -u) == 0 ]] || _sl_die "'up' must run as root (it installs packages and starts daemons)" || return 1
    if slurm_local_status; then
        _sl_say "already up"
        sinfo
        return 0
    fi
    if [[ -d $VBISWEEP_SLURM_STATE ]]; then
        _sl_say "found a partial cluster in $VBISWEEP_SLURM_STATE: stopping it first"
        slurm_local_down || return 1
    fi
    local p
    for p in slurmctld slurmd slurmctld-wlm slurmd-wlm; do
        if pgrep -x "$p" >/dev/null; then
            pgrep -a -x "$p" >&2 || true
            _sl_die "a $p not started by this script is running; not starting another"
            return 1
        fi
    done
    local t0=$SECONDS
    if ! _sl_up_steps; then
        _sl_say "up failed: stopping the daemons it started (logs kept in $VBISWEEP_SLURM_STATE/log; 'down' removes them)"
        _sl_stop slurmd
        _sl_stop slurmctld
        _sl_stop munged
        return 1
    fi
    _sl_say "up in $((SECONDS - t0))s"
    sinfo
}

# Stop the process in $STATE/NAME.pid (TERM, then KILL after a grace period).
_sl_stop() {
    local name=$1 pid i t0=$SECONDS
    pid=$(_sl_pid "$name") || {
        rm -f "$VBISWEEP_SLURM_STATE/$name.pid"
        return 0
    }
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 100; i++)); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.2
    done
    if kill -0 "$pid" 2>/dev/null; then
        _sl_say "$name (pid $pid) ignored SIGTERM for 20 s: SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
        sleep 0.5
    fi
    rm -f "$VBISWEEP_SLURM_STATE/$name.pid"
    _sl_say "$name (pid $pid) stopped in $((SECONDS - t0))s"
}

_sl_no_jobs() { [[ -z $(squeue -h -o %A 2>/dev/null) ]]; }

slurm_local_down() {
    [[ $(id -u) == 0 ]] || _sl_die "'down' must run as root" || return 1
    local rc=0 ids left
    if _sl_pid slurmctld >/dev/null && _sl_ctld_up; then
        ids=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
        if [[ -n ${ids// /} ]]; then
            _sl_say "cancelling jobs: $ids"
            # shellcheck disable=SC2086
            scancel $ids 2>/dev/null || true
            if _sl_pid slurmd >/dev/null; then
                _sl_wait_for 30 "cancelled jobs to finish" _sl_no_jobs ||
                    squeue >&2 || true
            fi
        fi
    fi
    _sl_stop slurmd
    _sl_stop slurmctld
    # A job step whose slurmd is gone: slurmstepd processes whose job ran under our spool dir.
    left=$(pgrep -x slurmstepd 2>/dev/null || true)
    if [[ -n $left ]]; then
        _sl_say "slurmstepd still running after the jobs were cancelled: $(pgrep -a -x slurmstepd | tr '\n' ';')"
        rc=1
    fi
    _sl_stop munged
    if [[ -f $VBISWEEP_SLURM_CONF ]] && grep -qF "$_SL_MARKER" "$VBISWEEP_SLURM_CONF"; then
        rm -f "$VBISWEEP_SLURM_CONF"
    fi
    rm -rf "$VBISWEEP_SLURM_SPOOL" "$VBISWEEP_SLURM_STATE"
    return "$rc"
}

if [[ ${BASH_SOURCE[0]} == "$0" ]]; then
    set -euo pipefail
    case ${1:-} in
    up) slurm_local_up ;;
    down) slurm_local_down ;;
    status)
        if slurm_local_status; then
            sinfo
        else
            echo "slurm_local: not up" >&2
            exit 1
        fi
        ;;
    *)
        echo "usage: $0 up|down|status" >&2
        exit 2
        ;;
    esac
fi
