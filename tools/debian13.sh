#!/usr/bin/env bash
# A Debian 13 (trixie) root with Debian's FreeCAD 1.0, to run this clone's commands inside.
#
#   tools/debian13.sh root          build the root once (cached outside the clone)
#   tools/debian13.sh run CMD...    run CMD in the clone, inside the root
#
# The root lives in $DEBIAN13_ROOT (default /var/cache/urbanwb/debian13) and is rebuilt only
# when this script's package list changes. Inside it the clone's parent folder appears at its
# own path (so ../shared/data is found), and the clone's .venv is the root's own venv, bound
# over it in a private mount namespace: the host's Debian 12 .venv is never touched.
set -euo pipefail

ROOT="${DEBIAN13_ROOT:-/var/cache/urbanwb/debian13}"
MIRROR="${DEBIAN13_MIRROR:-http://deb.debian.org/debian}"
CLONE="$(cd "$(dirname "$0")/.." && pwd)"
# What the project's Makefile installs on Debian 12 (APT_PKGS), plus what its recipes call.
PKGS="freecad freecad-python3 xvfb xauth xdotool x11-utils imagemagick python3-venv python3-pip
python3-numpy python3-lxml python3-matplotlib make git ca-certificates procps gdb nodejs"
STAMP_TEXT="trixie minbase; $PKGS"

need_root() {
  if [ "$(id -u)" != 0 ]; then exec sudo -E "$0" "$@"; fi
}

build_root() {
  if [ -f "$ROOT/.urbanwb-stamp" ] && [ "$(cat "$ROOT/.urbanwb-stamp")" = "$STAMP_TEXT" ]; then
    return 0
  fi
  command -v debootstrap >/dev/null || {
    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap
  }
  echo "Building the Debian 13 root in $ROOT (once)"
  # the binds live only in the private namespace of `inside`; and no other mount is crossed
  rm -rf --one-file-system "$ROOT.tmp"
  mkdir -p "$(dirname "$ROOT")"
  debootstrap --variant=minbase trixie "$ROOT.tmp" "$MIRROR" >"$ROOT.log" 2>&1 || {
    tail -20 "$ROOT.log" >&2
    echo "error: debootstrap failed (log: $ROOT.log)" >&2
    exit 1
  }
  cat >"$ROOT.tmp/etc/apt/sources.list" <<EOF
deb $MIRROR trixie main
deb $MIRROR trixie-updates main
deb ${MIRROR%/debian}/debian-security trixie-security main
EOF
  inside "$ROOT.tmp" / bash -c "apt-get update -q && DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -q --no-install-recommends $(echo $PKGS)" >>"$ROOT.log" 2>&1 || {
    tail -20 "$ROOT.log" >&2
    echo "error: installing FreeCAD in the Debian 13 root failed (log: $ROOT.log)" >&2
    exit 1
  }
  echo "$STAMP_TEXT" >"$ROOT.tmp/.urbanwb-stamp"
  rm -rf --one-file-system "$ROOT"
  mv "$ROOT.tmp" "$ROOT"
}

# inside ROOT DIR CMD...: CMD in DIR inside ROOT, with /proc, /dev, /sys, the network set-up
# and the clone bound in a private mount namespace (nothing to unmount afterwards).
inside() {
  local root="$1" dir="$2"
  shift 2
  # The host's CA bundle and pip configuration: the registries here are reached through them.
  mkdir -p "$root/etc/ssl/certs"
  cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
  [ -f /etc/ssl/certs/ca-certificates.crt ] && cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/host-ca.crt"
  [ -f /etc/pip.conf ] && cp /etc/pip.conf "$root/etc/pip.conf"
  # X servers' abstract sockets are shared with the host (one network namespace): make the
  # root's `xvfb-run -a` start at display 150, so a suite on the host can run beside it
  mkdir -p "$root/tmp" && chmod 1777 "$root/tmp"
  for n in $(seq 99 149); do : >"$root/tmp/.X$n-lock"; done
  local parent shared
  parent="$(dirname "$CLONE")"
  shared="${URBANWB_SHARED_DATA:-}"
  unshare --mount --propagation private bash -s -- "$root" "$dir" "$parent" "$CLONE" "$shared" "$@" <<'EOF'
set -e
root="$1" dir="$2" parent="$3" clone="$4" shared="$5"
shift 5
mount --rbind /proc "$root/proc"
mount --rbind /dev "$root/dev"
mount --rbind /sys "$root/sys"
mkdir -p "$root$parent" "$root/opt/urbanwb/venv"
mount --bind "$parent" "$root$parent"
if [ -n "$shared" ] && [ -d "$shared" ]; then mkdir -p "$root$shared"; mount --bind "$shared" "$root$shared"; fi
mkdir -p "$clone/.venv"
mount --bind "$root/opt/urbanwb/venv" "$root$clone/.venv"
cd "$root$dir"
keep=()
for v in CI URBANWB_SHARED_DATA URBANWB_ALLOW_MISSING_DATA URBANWB_DEBUG PYTEST_ADDOPTS; do
  [ -n "${!v:-}" ] && keep+=("$v=${!v}")
done
exec chroot "$root" /usr/bin/env -i HOME=/root TERM="${TERM:-dumb}" LANG=C.UTF-8 \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  PIP_CERT=/etc/ssl/certs/host-ca.crt REQUESTS_CA_BUNDLE=/etc/ssl/certs/host-ca.crt \
  SSL_CERT_FILE=/etc/ssl/certs/host-ca.crt PIP_DISABLE_PIP_VERSION_CHECK=1 \
  PIP_DEFAULT_TIMEOUT=180 "${keep[@]}" \
  bash -c 'cd "$0" && exec "$@"' "$dir" "$@"
EOF
}

case "${1:-}" in
  root)
    need_root "$@"
    build_root
    ;;
  run)
    need_root "$@"
    shift
    build_root
    inside "$ROOT" "$CLONE" "$@"
    ;;
  *)
    echo "usage: $0 root | run CMD..." >&2
    exit 2
    ;;
esac
