#!/bin/bash
# run_in_qemu.sh BUILD_DIR SCRIPT [ARGS...]
#
# Boots a stock Debian kernel under QEMU (TCG unless /dev/kvm is usable)
# with the vcan module, the host root mounted read-only at / (9p + chroot;
# folders under /tmp and /run that the job needs are exported too, at their
# own paths) and vcan0 up, runs SCRIPT ARGS... inside, and exits 0 only if it exited 0
# there. The kernel and initramfs are cached in BUILD_DIR/vcan-vm/.
# Any failure to prepare or boot the VM is a test failure, never a pass.
#
# With AUVPLAN_VCAN_ARCH=aarch64 the VM is an arm64 one instead
# (qemu-system-aarch64 -M virt, Debian's arm64 kernel, cached in
# BUILD_DIR/vcan-vm-aarch64/): SCRIPT then runs with an arm64 Debian user
# land (bash, coreutils, can-utils, iproute2; no Python) as its root and the
# host's folders the job needs bound in at their paths, so a static aarch64
# program runs natively in the guest. Its Python checks (vcan_python in
# lib.sh) are written to a check list and run here, on the host, after a
# PASS; they decide the verdict too.
#
# Environment:
#   AUVPLAN_VCAN_ARCH        x86_64 (default) or aarch64 (see above)
#   AUVPLAN_VCAN_KERNEL_DEB  use this linux-image .deb instead of apt-get download
#   AUVPLAN_VCAN_TIMEOUT     seconds before QEMU is killed (default 300)
#   AUVPLAN_VCAN_ACCEL       QEMU -accel value(s) of the x86-64 VM, e.g. "tcg"
#                            (default: kvm if /dev/kvm is usable and the CPU
#                            has vmx/svm, else tcg; the arm64 VM is always tcg)
#   AUVPLAN_VCAN_CONSOLE_COPY  copy the console log to this file at the end
#                            (removed at the start), for tests that read a
#                            part of a VM run's output (vcan_node_restart)
set -euo pipefail

die() {
  echo "run_in_qemu: FAIL: $*" >&2
  exit 1
}

[ $# -ge 2 ] || die "usage: $0 BUILD_DIR SCRIPT [ARGS...]"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build_dir=$(realpath -e "$1") || die "build dir '$1' does not exist"
script=$(realpath -e "$2") || die "script '$2' does not exist"
shift 2
[ -x "$script" ] || die "$script is not executable"
arch="${AUVPLAN_VCAN_ARCH:-x86_64}"
case "$arch" in
  x86_64) vm="$build_dir/vcan-vm" ;;
  aarch64) vm="$build_dir/vcan-vm-aarch64" ;;
  *) die "AUVPLAN_VCAN_ARCH=$arch: x86_64 or aarch64" ;;
esac
timeout_s="${AUVPLAN_VCAN_TIMEOUT:-300}"

# The guest sees the host through 9p at the same paths, except under /tmp
# and /run, where it mounts fresh tmpfs. Each directory the job needs from
# there (the top folder under /tmp or /run of the build dir, the scripts,
# the current directory and any existing path argument) is exported as an
# extra read-only 9p share and mounted back at its own path inside that
# tmpfs, so every path means the same on both sides. /proc, /sys and /dev
# are the guest's own; the kernel command line cannot hold spaces.
# The aarch64 VM's root is its own user land; each other top folder of a
# needed path (e.g. /work) is bound in from the host (bind_roots).
hidden_roots=()
bind_roots=()
add_root() {  # add_root PATH: records the /tmp or /run folder PATH lies in
  local p=$1 top r
  case "$p" in
    *[[:space:],]*) die "path with whitespace or comma not supported: $p" ;;
    /proc/* | /sys/* | /dev/*)
      die "$p is hidden inside the VM (it mounts its own /proc, /sys, /dev)" ;;
    /tmp/* | /run/*) ;;
    *)
      [ "$arch" = aarch64 ] || return 0
      top=${p#/}; top="/${top%%/*}"
      case "$top" in
        /bin | /sbin | /lib* | /usr | /etc | /var | /boot | /)
          die "$p is hidden inside the aarch64 VM (its own arm64 $top); use a folder elsewhere" ;;
      esac
      for r in "${bind_roots[@]}"; do [ "$r" = "$top" ] && return 0; done
      bind_roots+=("$top")
      return 0 ;;
  esac
  top=${p#/}; top=${top%%/*}   # tmp or run
  r=${p#/"$top"/}; r="/$top/${r%%/*}"
  for p in "${hidden_roots[@]}"; do [ "$p" = "$r" ] && return 0; done
  [ -d "$r" ] || die "$r is hidden inside the VM (its own /tmp, /run) and not a folder to export; move it into one"
  hidden_roots+=("$r")
}
for p in "$vm" "$script" "$here" "$PWD"; do add_root "$p"; done
for a in "$@"; do
  case "$a" in /*) [ -e "$a" ] && add_root "$(realpath "$a")" ;; esac
done
[ "${#hidden_roots[@]}" -le 8 ] || die "more than 8 folders under /tmp or /run: ${hidden_roots[*]}"

need() {
  command -v "$1" >/dev/null 2>&1 || die "'$1' not found: apt-get install $2"
}
if [ "$arch" = aarch64 ]; then
  need qemu-system-aarch64 qemu-system-arm
  need apt-get apt
else
  need qemu-system-x86_64 qemu-system-x86
fi
need cpio cpio
need dpkg-deb dpkg
need gzip gzip
need timeout coreutils
need flock util-linux
busybox=/bin/busybox
if [ "$arch" = x86_64 ]; then
  [ -x "$busybox" ] || die "$busybox not found: apt-get install busybox-static"
  if LC_ALL=C ldd "$busybox" >/dev/null 2>&1; then
    die "$busybox is dynamically linked; the initramfs needs busybox-static"
  fi
fi

mkdir -p "$vm/jobs"
exec 9>"$vm/.lock"
flock 9  # one preparer at a time; boots run in parallel afterwards

# --- aarch64: arm64 packages from the machine's Debian sources -------------
# apt with its own lists, cache and (empty) dpkg status under $vm/apt, so
# nothing of the host's package state is read or changed. The user land is
# the dependency closure of $userland_pkgs, unpacked with dpkg-deb -x (no
# maintainer scripts run; none is needed for these programs). Rebuilt when
# the package list changes; delete vcan-vm-aarch64/ for newer packages.
userland_pkgs="busybox-static bash coreutils grep sed mawk findutils procps iproute2 \
can-utils libc-bin usr-is-merged"
apt_arm64() {  # apt_arm64 apt-get|apt-cache ARGS...
  local tool=$1
  shift
  "$tool" -q -o APT::Architecture=arm64 -o APT::Architectures=arm64 \
    -o Dir::State::Lists="$vm/apt/lists" -o Dir::State::status="$vm/apt/status" \
    -o Dir::Cache="$vm/apt/cache" -o Debug::NoLocking=1 -o APT::Install-Recommends=0 "$@"
}
if [ "$arch" = aarch64 ]; then
  if [ ! -f "$vm/apt/.updated" ]; then
    rm -rf "$vm/apt" && mkdir -p "$vm/apt/lists/partial" "$vm/apt/cache/archives/partial"
    : >"$vm/apt/status"
    echo "run_in_qemu: apt-get update (arm64 lists, in $vm/apt)" >&2
    apt_arm64 apt-get update >&2 || die "apt-get update of the arm64 lists failed"
    touch "$vm/apt/.updated"
  fi
  userland="$vm/userland"
  # the links the maintainer scripts would make: the awk alternative, /bin/sh
  userland_stamp="$userland_pkgs; links awk sh"
  if [ "$(cat "$userland/.packages" 2>/dev/null)" != "$userland_stamp" ]; then
    echo "run_in_qemu: downloading the arm64 user land ($userland_pkgs and what they depend on)" >&2
    rm -f "$vm"/apt/cache/archives/*.deb  # only this closure is unpacked
    # shellcheck disable=SC2086  # the package list is meant to split
    apt_arm64 apt-get install --download-only -y $userland_pkgs >&2 ||
      die "apt-get install --download-only (arm64) failed"
    rm -rf "$userland.tmp" && mkdir -p "$userland.tmp"
    for d in "$vm"/apt/cache/archives/*.deb; do
      dpkg-deb -x "$d" "$userland.tmp" || die "dpkg-deb -x $d failed"
    done
    [ -x "$userland.tmp/bin/busybox" ] || die "no bin/busybox in the arm64 user land"
    [ -e "$userland.tmp/usr/bin/awk" ] || ln -s mawk "$userland.tmp/usr/bin/awk"
    [ -e "$userland.tmp/bin/sh" ] || ln -s bash "$userland.tmp/bin/sh"
    echo "$userland_stamp" >"$userland.tmp/.packages"
    rm -rf "$userland" && mv "$userland.tmp" "$userland"
  fi
  busybox="$userland/bin/busybox"
  add_root "$userland"
fi

# --- kernel ---------------------------------------------------------------
kdir="$vm/kernel"
if [ ! -f "$kdir/.extracted" ]; then
  deb="${AUVPLAN_VCAN_KERNEL_DEB:-}"
  if [ -z "$deb" ]; then
    deb=$(ls "$vm"/dl/linux-image-*.deb 2>/dev/null | head -n1 || true)
  fi
  if [ -z "$deb" ]; then
    need apt-get apt
    if [ "$arch" = aarch64 ]; then
      pkg=$(apt_arm64 apt-cache depends linux-image-arm64 2>/dev/null |
            awk '/Depends: linux-image-[0-9]/ {print $2; exit}' || true)
      [ -n "$pkg" ] || die "cannot resolve linux-image-arm64 in $vm/apt (delete it to update)"
      echo "run_in_qemu: downloading $pkg (arm64)" >&2
      rm -rf "$vm/dl.tmp" && mkdir -p "$vm/dl.tmp" && chmod 777 "$vm/dl.tmp"
      (cd "$vm/dl.tmp" && apt_arm64 apt-get download "$pkg" >&2) || die "apt-get download $pkg failed"
      rm -rf "$vm/dl" && mv "$vm/dl.tmp" "$vm/dl"
      deb=$(ls "$vm"/dl/linux-image-*.deb | head -n1)
    fi
  fi
  if [ -z "$deb" ]; then
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
          awk '/Depends: linux-image-[0-9]/ {print $2; exit}' || true)
    if [ -z "$pkg" ] && [ "$(id -u)" = 0 ]; then
      echo "run_in_qemu: apt lists have no linux-image-amd64; running apt-get update" >&2
      apt-get update -qq >&2 || die "apt-get update failed"
      pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
            awk '/Depends: linux-image-[0-9]/ {print $2; exit}' || true)
    fi
    [ -n "$pkg" ] || die "cannot resolve linux-image-amd64 (apt-get update, or set AUVPLAN_VCAN_KERNEL_DEB)"
    echo "run_in_qemu: downloading $pkg" >&2
    rm -rf "$vm/dl.tmp" && mkdir -p "$vm/dl.tmp" && chmod 777 "$vm/dl.tmp"
    (cd "$vm/dl.tmp" && apt-get download -q "$pkg" >&2) || die "apt-get download $pkg failed"
    rm -rf "$vm/dl" && mv "$vm/dl.tmp" "$vm/dl"
    deb=$(ls "$vm"/dl/linux-image-*.deb | head -n1)
  fi
  [ -f "$deb" ] || die "kernel package $deb not found"
  echo "run_in_qemu: extracting $(basename "$deb")" >&2
  rm -rf "$kdir.tmp" && mkdir -p "$kdir.tmp"
  dpkg-deb -x "$deb" "$kdir.tmp" || die "dpkg-deb -x $deb failed"
  basename "$deb" >"$kdir.tmp/.extracted"
  rm -rf "$kdir" && mv "$kdir.tmp" "$kdir"
fi
vmlinuz=$(ls "$kdir"/boot/vmlinuz-* 2>/dev/null | head -n1 || true)
[ -n "$vmlinuz" ] || die "no boot/vmlinuz-* in the kernel package"
moddir=$(ls -d "$kdir"/lib/modules/* 2>/dev/null | head -n1 || true)
[ -n "$moddir" ] || die "no lib/modules/* in the kernel package"

# --- initramfs (rebuilt when the init script, module list or kernel changes)
# Loaded in this order by guest_init.sh. A module missing from the kernel
# package is skipped (built in, or not needed by every test), except the
# required ones. sch_tbf, sch_prio, cls_basic and em_canid are for the
# TX-fault test (node_faults_inside.sh: tc qdiscs and a CAN-ID filter).
modules="virtio_ring virtio virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci \
9pnet 9pnet_virtio netfs fscache 9p can can-raw can-dev vcan \
sch_tbf sch_prio cls_basic em_canid"
required_modules=" can can-raw vcan "
initrd="$vm/initrd.img"
stamp="$(sha256sum "$here/guest_init.sh" | cut -d' ' -f1) $(basename "$moddir") $modules"
if [ ! -f "$initrd" ] || [ "$(cat "$vm/initrd.stamp" 2>/dev/null)" != "$stamp" ]; then
  tree="$vm/initramfs.tmp"
  rm -rf "$tree" && mkdir -p "$tree/bin" "$tree/modules"
  cp "$busybox" "$tree/bin/busybox"
  cp "$here/guest_init.sh" "$tree/init" && chmod 755 "$tree/init"
  : >"$tree/modules.order"
  for m in $modules; do
    f=$(find "$moddir/kernel" -name "$m.ko" -o -name "$m.ko.xz" -o -name "$m.ko.zst" \
          -o -name "$m.ko.gz" | head -n1)
    if [ -z "$f" ]; then
      case "$required_modules" in
        *" $m "*) die "module $m missing from $(basename "$moddir")" ;;
      esac
      echo "run_in_qemu: $m not a module in this kernel (built in?), skipped" >&2
      continue
    fi
    case "$f" in
      *.ko) cp "$f" "$tree/modules/$m.ko" ;;
      *.xz) xz -dc "$f" >"$tree/modules/$m.ko" || die "xz -d $f failed" ;;
      *.zst) zstd -dcq "$f" >"$tree/modules/$m.ko" || die "zstd -d $f failed" ;;
      *.gz) gzip -dc "$f" >"$tree/modules/$m.ko" || die "gzip -d $f failed" ;;
    esac
    echo "$m" >>"$tree/modules.order"
  done
  (cd "$tree" && find . | cpio -o -H newc --quiet | gzip -1) >"$initrd.tmp" ||
    die "cannot build the initramfs"
  mv "$initrd.tmp" "$initrd"
  echo "$stamp" >"$vm/initrd.stamp"
  rm -rf "$tree"
fi
flock -u 9

# --- boot -------------------------------------------------------------------
nonce=$(od -An -N8 -tx8 /dev/urandom | tr -d ' \n')
job="$vm/jobs/job-$nonce.sh"
log="$vm/console-$nonce.log"
# aarch64: the Python checks of the job are listed in $checks (written by
# the guest through a writable share) and run here after a PASS.
checks=""
if [ "$arch" = aarch64 ]; then
  checks="$vm/checks-$nonce"
  rm -rf "$checks" && mkdir -p "$checks"
fi
{
  echo "#!/bin/bash"
  printf 'cd %q || exit 1\n' "$PWD"
  [ -z "$checks" ] || printf 'export AUVPLAN_VCAN_CHECK_DIR=%q\n' "$checks"
  printf 'exec'
  printf ' %q' "$script" "$@"
  echo
} >"$job"
trap 'rm -f "$job"' EXIT

accel="${AUVPLAN_VCAN_ACCEL:-}"
if [ -z "$accel" ]; then
  accel=tcg
  # KVM only where the CPU offers it: some machines of this kind have a
  # /dev/kvm that opens but whose guests hang after the BIOS (no vmx/svm in
  # /proc/cpuinfo); a hung boot costs the whole timeout.
  if [ -r /dev/kvm ] && [ -w /dev/kvm ] && grep -qwE 'vmx|svm' /proc/cpuinfo; then
    accel=kvm
  fi
fi
accel_args=()
IFS=: read -r -a accels <<<"$accel"
for a in "${accels[@]}"; do accel_args+=(-accel "$a"); done
inner_timeout=$((timeout_s > 60 ? timeout_s - 30 : timeout_s))

share_args=()
shares=""
for i in "${!hidden_roots[@]}"; do
  share_args+=(-virtfs "local,path=${hidden_roots[$i]},mount_tag=tmp$i,security_model=none,readonly=on,multidevs=remap")
  shares="$shares${shares:+,}${hidden_roots[$i]}"
done
[ -z "$shares" ] || echo "run_in_qemu: also exporting $shares (hidden under the guest's own /tmp, /run)" >&2

console_copy="${AUVPLAN_VCAN_CONSOLE_COPY:-}"
[ -z "$console_copy" ] || rm -f "$console_copy"
cmdline="panic=-1 quiet auvplan_job=$job auvplan_nonce=$nonce auvplan_timeout=$inner_timeout${shares:+ auvplan_shares=$shares}"
if [ "$arch" = aarch64 ]; then
  # -cpu cortex-a57: TCG emulates it faster than "max" (no pointer
  # authentication to compute). The guest's user land is $userland, the
  # folders in bind_roots are bound in from the host, $checks is writable.
  binds=$(IFS=,; echo "${bind_roots[*]}")
  qemu=(qemu-system-aarch64 -M virt -cpu cortex-a57 -accel tcg)
  cmdline="console=ttyAMA0 $cmdline auvplan_root=$userland auvplan_binds=$binds auvplan_out=$checks"
  share_args+=(-virtfs "local,path=$checks,mount_tag=out,security_model=none,multidevs=remap")
  accel=tcg
else
  # no_timer_check: under TCG on a loaded host the kernel's IO-APIC timer
  # check can fail ("IO-APIC + timer doesn't work") and panic at boot.
  qemu=(qemu-system-x86_64 "${accel_args[@]}")
  cmdline="console=ttyS0 $cmdline no_timer_check"
fi
echo "run_in_qemu: booting $(basename "$vmlinuz") ($arch, $accel), job $job" >&2
start=$(date +%s)
set +e
timeout -k 10 "$timeout_s" "${qemu[@]}" -m 512 -nographic -no-reboot \
  -nic none -kernel "$vmlinuz" -initrd "$initrd" -append "$cmdline" \
  -virtfs local,path=/,mount_tag=host,security_model=none,readonly=on,multidevs=remap \
  "${share_args[@]}" \
  </dev/null 2>&1 | tee "$log"
qemu_rc=${PIPESTATUS[0]}
set -e
elapsed=$(($(date +%s) - start))
[ -z "$console_copy" ] || tr -d '\r' <"$log" >"$console_copy" || die "cannot write $console_copy"

verdict=$(tr -d '\r' <"$log" | sed -n "s/^VCAN-TEST-RESULT: \([A-Z]*\) nonce=$nonce\$/\1/p" | tail -n1)
case "$verdict" in
  PASS)
    if [ -n "$checks" ] && [ -s "$checks/checks.sh" ]; then
      echo "run_in_qemu: the job's checks, on the host ($checks/checks.sh):" >&2
      # each line is "python3 SCRIPT ARGS || rc=1" (vcan_python, lib.sh)
      (cd "$checks" && bash -c 'rc=0; . ./checks.sh; exit "$rc"') 2>&1 | tee -a "$log"
      [ "${PIPESTATUS[0]}" = 0 ] ||
        die "a check of the job failed on the host after ${elapsed}s (console log $log, inputs in $checks)"
    fi
    echo "run_in_qemu: PASS after ${elapsed}s (console log $log)" >&2
    rm -f "$log"
    [ -z "$checks" ] || rm -rf "$checks"
    exit 0 ;;
  FAIL) die "the script failed inside the VM after ${elapsed}s (console log $log)" ;;
  *)
    [ "$qemu_rc" = 124 ] && die "QEMU timed out after ${timeout_s}s with no verdict (console log $log)"
    die "QEMU exited with status $qemu_rc and no verdict after ${elapsed}s (console log $log)" ;;
esac
