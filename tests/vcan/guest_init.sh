#!/bin/busybox sh
# /init of the vcan test VM (see docs/vcan_testing.md). Loads the CAN and
# 9p modules, mounts the host root read-only at /host (and the host folders
# under /tmp, /run named by auvplan_shares= at their paths), creates vcan0, runs
# the job file named on the kernel command line inside chroot /host, and
# prints the verdict as one marker line on the serial console.
# The aarch64 VM (auvplan_root=DIR, a host folder with an arm64 user land)
# chroots into /newroot instead: a tmpfs with DIR's bin, sbin, lib, usr,
# etc, var and the host folders named by auvplan_binds= bound in, and the
# writable share "out" mounted at auvplan_out= (the job's check list).
/bin/busybox mkdir -p /proc /sys /dev /host /sbin /usr/bin /usr/sbin
/bin/busybox --install -s
export PATH=/bin:/sbin:/usr/bin:/usr/sbin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

job=""
nonce=""
shares=""
userland=""
binds=""
out=""
for arg in $(cat /proc/cmdline); do
  case "$arg" in
    auvplan_job=*) job="${arg#auvplan_job=}" ;;
    auvplan_nonce=*) nonce="${arg#auvplan_nonce=}" ;;
    auvplan_timeout=*) inner_timeout="${arg#auvplan_timeout=}" ;;
    auvplan_shares=*) shares="${arg#auvplan_shares=}" ;;
    auvplan_root=*) userland="${arg#auvplan_root=}" ;;
    auvplan_binds=*) binds="${arg#auvplan_binds=}" ;;
    auvplan_out=*) out="${arg#auvplan_out=}" ;;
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
# Folders of the host's /tmp and /run the job needs (a clone under /tmp):
# share tmpN is the N-th entry of auvplan_shares, mounted at /shares/N here
# and at its own path in the job's root below.
i=0
for dir in $(echo "$shares" | tr ',' ' '); do
  mkdir -p "/shares/$i" || fail "mkdir /shares/$i"
  mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 "tmp$i" "/shares/$i" ||
    fail "cannot mount the host's $dir (share tmp$i) over 9p"
  i=$((i + 1))
done
seen() {  # seen PATH: where the host's PATH is visible here
  seen_i=0
  for seen_dir in $(echo "$shares" | tr ',' ' '); do
    case "$1" in "$seen_dir" | "$seen_dir"/*) echo "/shares/$seen_i${1#"$seen_dir"}"; return ;; esac
    seen_i=$((seen_i + 1))
  done
  echo "/host$1"
}

root=/host
if [ -n "$userland" ]; then
  root=/newroot
  mkdir -p "$root" && mount -t tmpfs -o mode=755 newroot "$root" || fail "tmpfs $root"
  src=$(seen "$userland")
  for d in bin sbin lib usr etc var; do
    [ -d "$src/$d" ] || continue
    mkdir -p "$root/$d" && mount --bind "$src/$d" "$root/$d" || fail "bind $userland/$d"
  done
  for d in $(echo "$binds" | tr ',' ' '); do
    mkdir -p "$root$d" && mount --bind "/host$d" "$root$d" || fail "bind the host's $d"
  done
  mkdir -p "$root/proc" "$root/sys" "$root/dev" "$root/tmp" "$root/run"
fi
# Writable scratch and kernel file systems inside the (read-only) root.
mount -t proc proc "$root/proc" || fail "mount $root/proc"
mount -t sysfs sys "$root/sys" || fail "mount $root/sys"
mount -t devtmpfs dev "$root/dev" || fail "mount $root/dev"
# devtmpfs has no /dev/fd links; bash process substitution needs them.
ln -sf /proc/self/fd "$root/dev/fd"
ln -sf /proc/self/fd/0 "$root/dev/stdin"
ln -sf /proc/self/fd/1 "$root/dev/stdout"
ln -sf /proc/self/fd/2 "$root/dev/stderr"
mkdir -p "$root/dev/pts" "$root/dev/shm"
mount -t devpts devpts "$root/dev/pts"
mount -t tmpfs -o mode=1777 shm "$root/dev/shm"
mount -t tmpfs -o mode=1777 tmp "$root/tmp" || fail "mount $root/tmp"
mount -t tmpfs -o mode=755 run "$root/run" || fail "mount $root/run"
i=0
for dir in $(echo "$shares" | tr ',' ' '); do
  mkdir -p "$root$dir" && mount --bind "/shares/$i" "$root$dir" || fail "bind the host's $dir"
  i=$((i + 1))
done
if [ -n "$out" ]; then
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 out "$root$out" ||
    fail "cannot mount the check folder $out (share out) over 9p"
fi

ip link set lo up
ip link add dev vcan0 type vcan || fail "ip link add vcan0 failed"
ip link set up vcan0 || fail "ip link set up vcan0 failed"

[ -n "$job" ] || fail "no auvplan_job= on the kernel command line"
[ -f "$root$job" ] || fail "job file $job not visible in the guest"
echo "vcan-vm: running $job"
PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp TMPDIR=/tmp \
  AUVPLAN_IN_VCAN_VM=1 chroot "$root" /usr/bin/timeout -k 5 "${inner_timeout:-240}" /bin/bash "$job"
rc=$?
echo "vcan-vm: job exited with status $rc"
[ "$rc" -eq 0 ] && verdict PASS
verdict FAIL
