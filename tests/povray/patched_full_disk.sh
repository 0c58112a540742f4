# save_file and save_exact on a full disk (patch 0009): a 64 KiB tmpfs holds a good small map
# (and exact file); a shoot of the mirror scene whose map (87,804 bytes) or exact file does not
# fit fails with one error naming the file and why, exits non-zero without an image, and
# leaves the old file as it was and no temporary file. Needs root to mount the tmpfs (else
# skipped, 77).
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

disk=$TMP/disk
mkdir -p "$disk"
if ! mount -t tmpfs -o size=64k tmpfs "$disk" 2>/dev/null; then
  echo "skipped: cannot mount a tmpfs (needs root)"
  exit 77
fi
trap 'umount "$disk" 2>/dev/null; rm -rf "$TMP"' EXIT

# The old files: a map and an exact file of a small shoot, copied onto the tmpfs.
# (The scene's hooks, MapFile and ExactFile, not the Photon_* options: the cases run on the
# earlier series too.)
povray_run "$PATCHED_POVRAY" "$TMP/small" "$(scene mirror '' '#declare ExactFile = "mirror.exact";')" \
  Declare=PhotonCount=3000 || true
check_rendered "small shoot" "$TMP/small" || { finish; exit 1; }
cp "$TMP/small/mirror.ph" "$TMP/small/mirror.exact" "$disk/"
echo "old map: $(stat -c %s "$disk/mirror.ph") bytes, old exact file: $(stat -c %s "$disk/mirror.exact") bytes"

# refused WHAT DIR FILE OLD: the shoot in DIR failed on FILE (its old copy OLD), nothing lost.
refused() {
  local what=$1 dir=$2 file=$3 old=$4
  checks=$((checks + 1))
  [[ $code -ne 0 ]] || fail "$what: exit 0"
  flat_log "$dir"
  contains "Cannot save .*$file: cannot write: No space left on device" "$dir/log.flat"
  checks=$((checks + 1))
  cmp -s "$file" "$old" || fail "$what: the old $(basename "$file") was changed ($(stat -c %s "$file") bytes)"
  checks=$((checks + 1))
  compgen -G "$(dirname "$file")/.povcodec-*" >/dev/null &&
    fail "$what: a temporary file was left: $(ls -a "$(dirname "$file")")"
  checks=$((checks + 1))
  [[ -s $dir/image.ppm ]] && fail "$what: an image was written after the failed save"
  return 0
}

set +e
povray_run "$PATCHED_POVRAY" "$TMP/map" "$(scene mirror '' "#declare MapFile = \"$disk/mirror.ph\";")"
code=$?
set -e
refused "save_file on a full disk" "$TMP/map" "$disk/mirror.ph" "$TMP/small/mirror.ph"

# save_exact on the full disk, the map elsewhere: neither file is replaced.
cp "$TMP/small/mirror.ph" "$TMP/old.ph"
mkdir -p "$TMP/exact"
cp "$TMP/old.ph" "$TMP/exact/kept.ph"
set +e
povray_run "$PATCHED_POVRAY" "$TMP/exact" \
  "$(scene mirror '' "#declare MapFile = \"kept.ph\"; #declare ExactFile = \"$disk/mirror.exact\";")"
code=$?
set -e
refused "save_exact on a full disk" "$TMP/exact" "$disk/mirror.exact" "$TMP/small/mirror.exact"
checks=$((checks + 1))
cmp -s "$TMP/exact/kept.ph" "$TMP/old.ph" || fail "save_exact failed, but the map was replaced"

finish
