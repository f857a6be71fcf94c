#!/usr/bin/env bash
# Downloads Debian source packages into DEST through a private apt state: the deb-src lines
# are derived from this machine's Debian entries, and the machine's apt setup is read only.
# Usage: apt-source.sh DEST PACKAGE[=VERSION]...
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 DEST PACKAGE[=VERSION]..." >&2; exit 2; }
dest=$1; shift
command -v apt-get >/dev/null || { echo "apt-source: apt-get not found" >&2; exit 3; }
codename=$(. /etc/os-release 2>/dev/null && echo "${VERSION_CODENAME:-}")
[ -n "$codename" ] || { echo "apt-source: no VERSION_CODENAME in /etc/os-release" >&2; exit 3; }
state=$(mktemp -d)
trap 'rm -rf "$state"' EXIT
mkdir -p "$state/lists/partial" "$state/cache/archives/partial" "$state/parts"
list=$state/sources.list
suite_re="^${codename}(-updates|-security)?\$"

# One-line entries: "deb [opts] URI SUITE COMPONENT..." -> "deb-src ...".
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
  [ -r "$f" ] || continue
  awk -v re="$suite_re" '
    $1 == "deb" { i = 2; opts = ""
      if ($2 ~ /^\[/) { while ($i !~ /\]$/) { opts = opts " " $i; i++ } opts = opts " " $i; i++ }
      if ($(i + 1) ~ re) { $1 = "deb-src"; print } }' "$f" >> "$list"
done
# deb822 stanzas: keep the Debian suites, Types: deb-src.
for f in /etc/apt/sources.list.d/*.sources; do
  [ -r "$f" ] || continue
  awk -v re="$suite_re" '
    function flush() { if (uris != "" && suites != "" && deb) {
        print "Types: deb-src"; print "URIs: " uris; print "Suites: " suites
        print "Components: " comps; if (key != "") print "Signed-By: " key; print "" }
      uris = suites = comps = key = ""; deb = 0 }
    /^[ \t]*$/ { flush(); next }
    /^#/ { next }
    $1 == "Types:" { for (i = 2; i <= NF; i++) if ($i == "deb") deb = 1 }
    $1 == "URIs:" { uris = $2 }
    $1 == "Components:" { $1 = ""; comps = substr($0, 2) }
    $1 == "Signed-By:" { key = $2 }
    $1 == "Enabled:" && $2 == "no" { deb = 0; uris = "" }
    $1 == "Suites:" { for (i = 2; i <= NF; i++) if ($i ~ re) suites = suites (suites == "" ? "" : " ") $i }
    END { flush() }' "$f" > "$state/parts/$(basename "$f")"
done
if ! grep -qs . "$list" "$state"/parts/*.sources; then
  echo "apt-source: this machine's apt configuration names no Debian $codename repository" >&2
  exit 3
fi

opts=(-o "Dir::Etc::SourceList=$list" -o "Dir::Etc::SourceParts=$state/parts"
      -o "Dir::State::Lists=$state/lists" -o "Dir::Cache=$state/cache"
      -o "Dir::Cache::pkgcache=" -o "Dir::Cache::srcpkgcache=" -o "Debug::NoLocking=1")
# The private state is root's own temporary folder: download there without the _apt sandbox.
[ "$(id -u)" -ne 0 ] || opts+=(-o "APT::Sandbox::User=root")
apt-get -qq "${opts[@]}" update >&2 || { echo "apt-source: apt-get update failed" >&2; exit 4; }
mkdir -p "$dest"
cd "$dest"
# One package at a time; a package whose newest version cannot be fetched (a mirror without
# the security pool) falls back, with a warning, to the version of the release itself.
for pkg in "$@"; do
  apt-get -qq "${opts[@]}" source --download-only "$pkg" >&2 && continue
  case $pkg in
    *=* | */*) echo "apt-source: apt-get source $pkg failed" >&2; exit 4 ;;
  esac
  echo "apt-source: WARNING: the newest $pkg cannot be fetched; taking $pkg/$codename (the release's version)" >&2
  apt-get -qq "${opts[@]}" source --download-only "$pkg/$codename" >&2 ||
    { echo "apt-source: apt-get source $pkg failed" >&2; exit 4; }
done
