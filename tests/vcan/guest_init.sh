#!/bin/busybox sh
# /init of the vcan test VM (see docs/vcan_testing.md). Loads the CAN and
# 9p modules, mounts the host root read-only at /host (and the host folders
# under /tmp, /run named by auvplan_shares= at their paths), creates vcan0, runs
# the job file named on the kernel command line inside chroot /host, and
# prints the verdict as one marker line on the serial console.
/bin/busybox mkdir -p /proc /sys /dev /host /sbin /usr/bin /usr/sbin
/bin/busybox --install -s
export PATH=/bin:/sbin:/usr/bin:/usr/sbin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

job=""
nonce=""
shares=""
for arg in $(cat /proc/cmdline); do
  case "$arg" in
    auvplan_job=*) job="${arg#auvplan_job=}" ;;
    auvplan_nonce=*) nonce="${arg#auvplan_nonce=}" ;;
    auvplan_timeout=*) inner_timeout="${arg#auvplan_timeout=}" ;;
    auvplan_shares=*) shares="${arg#auvplan_shares=}" ;;
  esac
done

verdict() {
  echo "VCAN-TEST-RESULT: $1 nonce=$nonce"
  sync
  poweroff -f
  sleep 5
  exit 1  # init exiting panics the kernel; panic=-1 + -no-reboot ends QEMU
}
fail() {
  echo "vcan-vm: $*"
  verdict FAIL
}

echo "vcan-vm: kernel $(uname -r), loading modules"
for m in $(cat /modules.order); do
  insmod "/modules/$m.ko" || fail "insmod $m failed"
done
[ -d /sys/module/can_raw ] || fail "can-raw not loaded"
[ -d /sys/module/vcan ] || fail "vcan not loaded"

mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 host /host ||
  fail "cannot mount the host root over 9p"
# Writable scratch and kernel file systems inside the (read-only) host view.
mount -t proc proc /host/proc || fail "mount /host/proc"
mount -t sysfs sys /host/sys || fail "mount /host/sys"
mount -t devtmpfs dev /host/dev || fail "mount /host/dev"
# devtmpfs has no /dev/fd links; bash process substitution needs them.
ln -sf /proc/self/fd /host/dev/fd
ln -sf /proc/self/fd/0 /host/dev/stdin
ln -sf /proc/self/fd/1 /host/dev/stdout
ln -sf /proc/self/fd/2 /host/dev/stderr
mkdir -p /host/dev/pts /host/dev/shm
mount -t devpts devpts /host/dev/pts
mount -t tmpfs -o mode=1777 shm /host/dev/shm
mount -t tmpfs -o mode=1777 tmp /host/tmp || fail "mount /host/tmp"
mount -t tmpfs -o mode=755 run /host/run || fail "mount /host/run"
# Folders of the host's /tmp and /run the job needs (a clone under /tmp):
# share tmpN is the N-th entry of auvplan_shares, mounted at its own path.
i=0
for dir in $(echo "$shares" | tr ',' ' '); do
  mkdir -p "/host$dir" || fail "mkdir /host$dir"
  mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 "tmp$i" "/host$dir" ||
    fail "cannot mount the host's $dir (share tmp$i) over 9p"
  i=$((i + 1))
done

ip link set lo up
ip link add dev vcan0 type vcan || fail "ip link add vcan0 failed"
ip link set up vcan0 || fail "ip link set up vcan0 failed"

[ -n "$job" ] || fail "no auvplan_job= on the kernel command line"
[ -f "/host$job" ] || fail "job file $job not visible in the guest"
echo "vcan-vm: running $job"
PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp TMPDIR=/tmp \
  AUVPLAN_IN_VCAN_VM=1 chroot /host /usr/bin/timeout -k 5 "${inner_timeout:-240}" /bin/bash "$job"
rc=$?
echo "vcan-vm: job exited with status $rc"
[ "$rc" -eq 0 ] && verdict PASS
verdict FAIL
