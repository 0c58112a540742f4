# The Photon_* options of patched master (tools/povray/master/0009, docs/upstream.md) on a
# bundled scene as it is (scenes/mirror.pov saves its own mirror.ph):
#  - Photon_Direction_Code=fs264 / oct24 with Photon_Save_File: a map in that scheme, the
#    scene's own save_file overridden with a warning naming both; the map loaded back
#    (Photon_Load_File) renders pixel-identical to the shoot;
#  - a scene whose direction_code says oct24 follows Photon_Direction_Code=fs264, with the
#    warning, and saves the same map as the option alone;
#  - names in any case (the option, an INI file, the scene's keyword), an unknown name is one
#    error listing the choices, Photon_Save_File with Photon_Load_File is an error, a scene
#    without a photons block gets one warning, a scene's own block without options gets none
#    and saves the map unpatched master saves, byte for byte.
# Master's series has no save_exact/load_exact, so neither has options here.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"
source "$SRC/tests/povray/lib/options.sh"

photon_options_checks "$POVRAY_MASTER_PATCHED" oct24 "the choices are legacy, fs264 and oct24"

# Without options: the map and pixels of unpatched master.
povray_run "$POVRAY_MASTER" "$TMP/unpatched" "$mirror" || true
check_rendered "unpatched master" "$TMP/unpatched" && {
  checks=$((checks + 1))
  cmp -s "$TMP/plain/mirror.ph" "$TMP/unpatched/mirror.ph" ||
    fail "no options: the map differs from unpatched master's: $(cmp "$TMP/plain/mirror.ph" "$TMP/unpatched/mirror.ph" 2>&1)"
  same_pixels "no options vs unpatched master" "$TMP/plain" "$TMP/unpatched"
}

finish
