#!/usr/bin/env bash
# Makes sure the Docker engine has the base image docker/Dockerfile starts from (debian:bookworm).
# Nothing happens when the image is there or can be pulled. Otherwise (no registry reachable) the
# image is made here: a minbase debootstrap of bookworm from this machine's configured Debian
# mirror, imported with `docker import` and tagged debian:bookworm (and debian:12).
#
#   scripts/cluster/docker-base.sh [--mirror URL] [--force]
#
#   --mirror URL   the Debian mirror (default: the first deb.debian.org-style URI in
#                  /etc/apt/sources.list or /etc/apt/sources.list.d/*.sources)
#   --force        make the image locally even when one exists (replaces the tag)
# Needs root (debootstrap) and the packages debootstrap and docker.io.
set -euo pipefail

image=debian:bookworm
mirror=""
force=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --mirror) mirror=$2; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "docker-base.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

docker info >/dev/null 2>&1 || { echo "docker-base.sh: no Docker engine answers (start dockerd first)" >&2; exit 1; }

if [[ $force -eq 0 ]]; then
  if docker image inspect "$image" >/dev/null 2>&1; then
    echo "docker-base.sh: $image is already there ($(docker image inspect -f '{{.Id}}' "$image" | cut -c1-19))"
    exit 0
  fi
  echo "docker-base.sh: $image is missing; trying to pull it"
  if timeout 60 docker pull "$image" >/dev/null 2>&1; then
    echo "docker-base.sh: pulled $image"
    exit 0
  fi
  echo "docker-base.sh: cannot pull $image (no registry reachable); making it locally"
fi

# the mirror this machine's apt uses (one-line or deb822 format)
if [[ -z $mirror ]]; then
  mirror=$( (grep -hE '^\s*deb\s' /etc/apt/sources.list 2>/dev/null | awk '{print $2}'
             grep -hE '^\s*URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '{print $2}') |
           grep -v -- '-security' | head -n1 || true)
fi
[[ -n $mirror ]] || { echo "docker-base.sh: no Debian mirror configured; give one with --mirror URL" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "docker-base.sh: debootstrap is missing (apt-get install -y debootstrap)" >&2; exit 1; }
[[ $(id -u) -eq 0 ]] || { echo "docker-base.sh: debootstrap needs root" >&2; exit 1; }

root=$(mktemp -d /var/tmp/gs-bookworm.XXXXXX)
trap 'rm -rf "$root"' EXIT
echo "docker-base.sh: debootstrap --variant=minbase bookworm from $mirror (a few minutes)"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.log" 2>&1 ||
  { echo "docker-base.sh: debootstrap failed; the end of its log:" >&2; tail -n 20 "$root.log" >&2; rm -f "$root.log"; exit 1; }
rm -f "$root.log"

# what the official image does too: the mirror and the security suite, no caches, no documentation
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb ${mirror%/debian}/debian-security bookworm-security main
EOF
cat >"$root/etc/dpkg/dpkg.cfg.d/docker-nodoc" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
EOF
echo 'APT::Install-Recommends "false";' >"$root/etc/apt/apt.conf.d/docker-no-recommends"
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/archives/*.deb "$root"/usr/share/doc/* "$root"/usr/share/man/*

tar -C "$root" --numeric-owner -c . |
  docker import --change 'CMD ["bash"]' --message "debootstrap minbase bookworm from $mirror" - "$image" >/dev/null
docker tag "$image" debian:12
echo "docker-base.sh: made $image locally: $(docker image inspect -f '{{.Id}}' "$image" | cut -c1-19)," \
     "$(docker image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1/1e6}')"
