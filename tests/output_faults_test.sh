#!/usr/bin/env bash
# Output faults that files alone cannot set up: the disk fills up while the frames are written
# (a small tmpfs when this machine lets us mount one, and always a file-size limit, which makes
# write(2) fail the same way), and a folder that cannot be written. Each run must exit 1 with
# one line naming the output and the system's reason, leave no temporary behind, and leave an
# existing output exactly as it was.
set -uo pipefail
cli=$1
work=$(mktemp -d)
mounted=""
cleanup() {
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  chmod -R u+w "$work" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$cli" generate "$work/s.ply" --vertices 3000 --seed 1 --shape blobby || fail "generate"
"$cli" generate "$work/t.ply" --vertices 3000 --seed 2 --shape ellipsoid || fail "generate"
"$cli" generate "$work/small_s.ply" --vertices 100 --seed 3 --shape sphere || fail "generate"
"$cli" generate "$work/small_t.ply" --vertices 100 --seed 4 --shape sphere || fail "generate"

# expect_fault DIR EXPECTED_REASON COMMAND...: exit 1, one line naming DIR/out and the reason,
# DIR holds what it held before.
expect_fault() {
  local dir=$1 reason=$2
  shift 2
  local before after out status
  before=$(cd "$dir" && find . | sort && find . -type f -exec md5sum {} + | sort)
  out=$("$@" 2>&1)
  status=$?
  # A warning of the run (e.g. an unsure automatic correspondence) may precede the error.
  out=$(printf '%s\n' "$out" | grep -v '^metamorph: warning: ')
  after=$(cd "$dir" && find . | sort && find . -type f -exec md5sum {} + | sort)
  [ "$status" -eq 1 ] || fail "exit $status, not 1: $out"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "not one line: $out"
  case "$out" in
    "metamorph: error: $dir/out"*"$reason"*) ;;
    *) fail "message does not name $dir/out and '$reason': $out" ;;
  esac
  [ "$before" = "$after" ] || fail "the folder changed: $out"
  echo "ok: $out"
}

# 1. A file-size limit (any user, any machine): write(2) fails with EFBIG. The signal that would
#    kill the process at the limit is ignored, as a shell does for its background jobs.
mkdir "$work/limit"
"$cli" morph "$work/small_s.ply" "$work/small_t.ply" -o "$work/limit/out" --frames 2 -q ||
  fail "the small morph"
expect_fault "$work/limit" "File too large" \
  bash -c 'trap "" XFSZ; ulimit -f 256; exec "$0" "$@"' \
  "$cli" morph "$work/s.ply" "$work/t.ply" -o "$work/limit/out" --frames 20 -q --force

# 2. A full disk: a 4 MiB tmpfs holding a previous output.
if mkdir "$work/full" && mount -t tmpfs -o size=4m tmpfs "$work/full" 2>/dev/null; then
  mounted="$work/full"
  "$cli" morph "$work/small_s.ply" "$work/small_t.ply" -o "$work/full/out" --frames 2 -q ||
    fail "the small morph on the tmpfs"
  expect_fault "$work/full" "No space left on device" \
    "$cli" morph "$work/s.ply" "$work/t.ply" -o "$work/full/out" --frames 20 -q --force
  umount "$work/full" && mounted=""
else
  echo "skipped: cannot mount a tmpfs here (the file-size limit above covers the same path)"
fi

# 3. A folder that cannot be written: read-only for a normal user; root ignores permissions, so
#    there a read-only tmpfs is used when it can be mounted.
mkdir "$work/locked"
if [ "$(id -u)" -ne 0 ]; then
  chmod a-w "$work/locked"
  expect_fault "$work/locked" "Permission denied" \
    "$cli" morph "$work/small_s.ply" "$work/small_t.ply" -o "$work/locked/out" -q
elif mount -t tmpfs -o ro,size=1m tmpfs "$work/locked" 2>/dev/null; then
  mounted="$work/locked"
  expect_fault "$work/locked" "Read-only file system" \
    "$cli" morph "$work/small_s.ply" "$work/small_t.ply" -o "$work/locked/out" -q
else
  echo "skipped: root cannot be refused a plain folder and no read-only tmpfs can be mounted"
fi
echo "output faults ok"
