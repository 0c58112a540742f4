# The Photon_* options (patch 0008, docs/povray-options.md) on a bundled scene as it is
# (scenes/mirror.pov saves its own mirror.ph):
#  - Photon_Direction_Code=fs264 / oct24 with Photon_Save_File and Photon_Save_Exact: a map in
#    that scheme and an exact file, the scene's own save_file overridden with a warning naming
#    both; the map loaded back (Photon_Load_File) renders pixel-identical to the shoot; the exact
#    file loads (Photon_Load_Exact);
#  - a scene whose direction_code says tuned16 follows Photon_Direction_Code=fs264, with the
#    warning, and saves the same map as the option alone;
#  - names in any case, options from an INI file, an unknown name is one error listing the
#    choices, Photon_Save_File with Photon_Load_File is an error, a scene without a photons block
#    gets one warning, a scene's own block without options gets none.
# The checks master's series shares are in tests/povray/lib/options.sh.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
source "$SRC/tests/povray/lib/options.sh"

# After each scheme's shoot (DIR): the exact file it saved, and loading it with the map.
photon_options_after() {
  local code=$1 d=$2
  checks=$((checks + 1))
  [[ $(head -c 8 "$d/opt.exact") == PVCEXACT ]] || fail "$code: opt.exact is no exact file"
  povray_run "$PATCHED_POVRAY" "$d.exact" "$mirror" Photon_Load_File="$d/opt.ph" \
    Photon_Load_Exact="$d/opt.exact" || true
  check_rendered "$code load with exact directions" "$d.exact" || true
}

photon_options_checks "$PATCHED_POVRAY" tuned16 'the choices are "legacy", "fs264"' Photon_Save_Exact=opt.exact

finish
