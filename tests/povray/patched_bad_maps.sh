# The patched POV-Ray's load_file refuses a bad map with one clear error that names the file,
# and exits without a crash and without an image: counts that do not fit the file size, a
# damaged trailer, a trailer of an unknown version or scheme, another table, a body whose CRC
# does not match, bytes after the media section that are no trailer. (The stock povray checks
# none of this.) Each case is a good map shot by the patched POV-Ray, damaged in one way; where
# the damage is inside the trailer its own CRC is made to match, so that the check named is the
# one that fires.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
source "$SRC/tests/povray/lib/bad_maps.sh"

bad_map_checks "$PATCHED_POVRAY" truncated count trailer-crc version scheme table body junk legacy-truncated

finish
