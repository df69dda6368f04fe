#!/usr/bin/env bash
# A single-node SLURM cluster on this machine (controller and compute node in one), for
# running and testing tools/slurm/brakefe-array.sh. Idempotent: installs slurm-wlm and
# munge only when missing, writes the munge key and slurm.conf only when missing (or when
# slurm.conf names another host), and starts munged, slurmctld and slurmd only when they
# are not running. Needs root (apt-get, /etc). Exits 0 once the node accepts jobs.
set -euo pipefail

if ! command -v sbatch >/dev/null 2>&1 || ! [ -x /usr/sbin/munged ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurm-wlm munge >/dev/null
fi

host=$(hostname -s)
mkdir -p /etc/munge /var/log/munge /run/munge /var/lib/munge
[ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
chown -R munge:munge /etc/munge /var/log/munge /run/munge /var/lib/munge
chmod 400 /etc/munge/munge.key
# --force: start over the socket a killed munged left behind
pgrep -x munged >/dev/null || su -s /bin/sh munge -c "/usr/sbin/munged --force"

mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
conf=/etc/slurm/slurm.conf
if ! grep -qx "SlurmctldHost=$host" "$conf" 2>/dev/null; then
  mem=$(( $(free -m | awk '/Mem:/{print $2}') * 8 / 10 ))
  cat > "$conf" <<CONF
ClusterName=brakefe
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
fi
pgrep -x slurmctld >/dev/null || { slurmctld; sleep 1; }
pgrep -x slurmd >/dev/null || slurmd

# wait (up to 30 s) until the node is up
for _ in $(seq 30); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  case "$state" in
    idle*|mix*|alloc*) sinfo; exit 0 ;;
  esac
  sleep 1
done
echo "single-node SLURM: node $host not up (state '${state:-none}'); see /var/log/slurm/" >&2
exit 1
