#!/usr/bin/env bash
# A real single-node SLURM 22.05 (Debian 12 packages) for tests/test_slurm.py; run as root.
# Adapted from the recipe in ../shared/recipes/slurm-local.md; see docs/slurm.md.
#   .ci/slurm-local.sh up       install what is missing, start the daemons, print the partition
#   .ci/slurm-local.sh down     cancel jobs, stop the daemons this script started (by PID), clean up
#   .ci/slurm-local.sh status   exit 0 if a cluster started by this script is up and idle
# `up` is idempotent: a healthy cluster from an earlier `up` (same mode) is reused; a broken or
# half-started one is taken down first. Exit codes: 3 = the packages cannot be installed (no
# apt-get or no archive), 4 = a SLURM that this script did not start is present (left alone).
# GAITSTATS_SLURM_ACCOUNTING=dbd (default): slurmdbd + MariaDB, so sacct works (the plugin's
#   default status command, as on a real cluster).
# GAITSTATS_SLURM_ACCOUNTING=none: no database; snakemake then NEEDS
#   --slurm-status-command squeue (without it, it hangs: recipe pitfall 2).
# GAITSTATS_SLURM_DIR: state, spool, logs, PIDs and database (default /tmp/gaitstats-slurm);
#   it must be traversable by user mysql. slurm.conf itself must be /etc/slurm/slurm.conf
#   (SLURM_CONF is not honoured inside jobs: recipe pitfall 1).
set -euo pipefail
: "${GAITSTATS_SLURM_DIR:=/tmp/gaitstats-slurm}"
: "${GAITSTATS_SLURM_ACCOUNTING:=dbd}"
DIR=$GAITSTATS_SLURM_DIR
MODE=$GAITSTATS_SLURM_ACCOUNTING
CONF_DIR=/etc/slurm
RUN="$DIR/run"
LOG="$DIR/log"
MARK="# written by gaitstats .ci/slurm-local.sh"

case "$MODE" in dbd | none) ;; *) echo "GAITSTATS_SLURM_ACCOUNTING must be dbd or none, not '$MODE'" >&2; exit 2 ;; esac

wait_for() {  # wait_for SECONDS CMD...  -- poll every 0.1 s
    local n=$(($1 * 10))
    shift
    for _ in $(seq 1 "$n"); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
    echo "slurm-local: timeout waiting for: $*" >&2
    return 1
}

start() {  # start NAME CMD...  -- a foreground daemon in the background, its PID recorded
    local name=$1
    shift
    setsid "$@" >"$LOG/$name.out" 2>&1 </dev/null &
    echo $! >"$RUN/$name.pid"
}

alive() {  # alive NAME  -- the daemon recorded under NAME is running
    [ -f "$RUN/$1.pid" ] && kill -0 "$(cat "$RUN/$1.pid")" 2>/dev/null
}

wanted() {  # the daemons of the recorded (or requested) mode
    local mode
    mode=$(cat "$DIR/mode" 2>/dev/null || echo "$MODE")
    if [ "$mode" = dbd ]; then echo "munged mariadbd slurmdbd slurmctld slurmd"; else echo "munged slurmctld slurmd"; fi
}

status() {
    [ -f "$DIR/mode" ] || return 1
    local name
    for name in $(wanted); do alive "$name" || return 1; done
    sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)$'
}

ours() {  # the SLURM config present is ours (or there is none)
    local f
    for f in "$CONF_DIR/slurm.conf" "$CONF_DIR/slurmdbd.conf"; do
        [ ! -e "$f" ] || head -n 1 "$f" | grep -qxF "$MARK" || return 1
    done
}

install_packages() {
    local pkgs="munge slurmctld slurmd slurm-client" missing="" p
    [ "$MODE" = dbd ] && pkgs="$pkgs slurmdbd mariadb-server"
    for p in $pkgs; do
        dpkg-query -W -f '${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
    done
    [ -z "$missing" ] && return 0
    command -v apt-get >/dev/null || { echo "slurm-local: apt-get not found; cannot install$missing" >&2; exit 3; }
    export DEBIAN_FRONTEND=noninteractive
    # the packages do not start their daemons here (policy-rc.d, no systemd): recipe pitfall 8
    if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing >"$DIR/apt.log" 2>&1; }; then
        echo "slurm-local: apt-get install$missing failed (see $DIR/apt.log)" >&2
        tail -n 5 "$DIR/apt.log" >&2 || true
        exit 3
    fi
}

write_slurm_conf() {
    local cpus mem acct
    cpus=$(nproc)
    mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)  # <= real, else the node drains
    acct="AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$LOG/jobcomp.txt"
    [ "$MODE" = dbd ] && acct="AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost"
    mkdir -p "$CONF_DIR"
    cat >"$CONF_DIR/slurm.conf" <<EOF
$MARK
ClusterName=ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
KillWait=5
MinJobAge=300
SlurmctldPidFile=$RUN/slurmctld.daemon.pid
SlurmdPidFile=$RUN/slurmd.daemon.pid
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldLogFile=$LOG/slurmctld.log
SlurmdLogFile=$LOG/slurmd.log
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=1000
$acct
JobAcctGatherType=jobacct_gather/linux
NodeName=localhost NodeHostname=localhost CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start_database() {
    install -d -o mysql -g mysql "$DIR/mysql"
    [ -d /run/mysqld ] || { install -d -o mysql -g mysql /run/mysqld; echo /run/mysqld >>"$DIR/created"; }
    mariadb-install-db --user=mysql --datadir="$DIR/mysql" --skip-test-db \
        --auth-root-authentication-method=socket >"$LOG/mariadb-install.log" 2>&1
    # pid file and socket where user mysql can write (else it segfaults on exit): pitfall 9
    start mariadbd mariadbd --user=mysql --datadir="$DIR/mysql" --skip-networking \
        --socket=/run/mysqld/mysqld.sock --pid-file=/run/mysqld/mariadbd.pid \
        --innodb-buffer-pool-size=128M --innodb-lock-wait-timeout=900
    wait_for 30 mariadb-admin ping
    mariadb -e "CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY 'slurmci';
                GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost'; FLUSH PRIVILEGES;"
    cat >"$CONF_DIR/slurmdbd.conf" <<EOF
$MARK
AuthType=auth/munge
DbdHost=localhost
SlurmUser=root
LogFile=$LOG/slurmdbd.log
PidFile=$RUN/slurmdbd.daemon.pid
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=slurm
StoragePass=slurmci
StorageLoc=slurm_acct_db
EOF
    chmod 600 "$CONF_DIR/slurmdbd.conf"  # slurmdbd refuses a readable file
    start slurmdbd slurmdbd -D
    wait_for 60 sacctmgr -n list cluster  # the first start creates the tables
    sacctmgr -i add cluster ci >/dev/null
    sacctmgr -i add account ci Description=ci Organization=ci >/dev/null
    sacctmgr -i add user root Account=ci DefaultAccount=ci >/dev/null
}

up() {
    [ "$(id -u)" = 0 ] || { echo "slurm-local: must run as root" >&2; exit 2; }
    if status && [ "$(cat "$DIR/mode")" = "$MODE" ]; then
        echo "slurm-local: reusing the cluster already up in $DIR (mode $MODE)"
        sinfo
        return 0
    fi
    [ -d "$DIR" ] && down  # half-started, dead or the other mode: start from scratch
    ours || { echo "slurm-local: $CONF_DIR has a SLURM config not written by this script; leaving it alone" >&2; exit 4; }
    if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null || pgrep -x slurmdbd >/dev/null; then
        echo "slurm-local: a SLURM daemon not started by this script is running; leaving it alone" >&2
        exit 4
    fi
    mkdir -p "$RUN" "$LOG" "$DIR/state" "$DIR/spool"
    install_packages
    echo "$MODE" >"$DIR/mode"
    write_slurm_conf

    # munge: the package made /etc/munge/munge.key; munged runs as user munge (setpriv: pitfall 8)
    [ -d /run/munge ] || { install -d -o munge -g munge -m 0755 /run/munge; echo /run/munge >>"$DIR/created"; }
    start munged setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged --foreground
    wait_for 10 munge -n

    [ "$MODE" = dbd ] && start_database

    start slurmctld slurmctld -D -i
    wait_for 30 bash -c 'scontrol ping | grep -q UP'
    start slurmd slurmd -D -N localhost
    wait_for 30 bash -c 'sinfo -h -o %t | grep -qx idle'
    sinfo
}

down() {
    if [ -f "$RUN/slurmctld.pid" ] && alive slurmctld; then
        # cancel jobs first, so no slurmstepd outlives slurmd
        scancel --user=root 2>/dev/null || true
        wait_for 15 bash -c '[ -z "$(squeue -h -t R,CG,PD 2>/dev/null)" ]' || true
    fi
    # SIGTERM to a whole tier at once, then wait (about 2 s per tier instead of per daemon)
    local tier name pid pids
    for tier in "slurmd slurmctld slurmdbd" "mariadbd munged"; do
        pids=""
        for name in $tier; do
            [ -f "$RUN/$name.pid" ] || continue
            pid=$(cat "$RUN/$name.pid")
            kill "$pid" 2>/dev/null && pids="$pids $pid"
            rm -f "$RUN/$name.pid"
        done
        for pid in $pids; do
            for _ in $(seq 1 150); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
        done
    done
    if ours; then rm -f "$CONF_DIR/slurm.conf" "$CONF_DIR/slurmdbd.conf"; fi
    if [ -f "$DIR/created" ]; then
        while read -r d; do rm -rf "$d"; done <"$DIR/created"
    fi
    rm -rf "$DIR"
}

case "${1:-}" in
    up) up ;;
    down) down ;;
    status) status ;;
    *) echo "usage: $0 up|down|status" >&2; exit 2 ;;
esac
