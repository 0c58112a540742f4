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
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

mirror=$SRC/scenes/mirror.pov
# scheme_of MAP: the scheme povcodec info reads in MAP.
scheme_of() { "$POVCODEC" info --json "$1" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)[0]["scheme"])'; }

for code in fs264 oct24; do
  d=$TMP/$code
  povray_run "$PATCHED_POVRAY" "$d" "$mirror" Photon_Direction_Code=$code Photon_Save_File=opt.ph \
    Photon_Save_Exact=opt.exact || true
  check_rendered "$code shoot" "$d" || continue
  flat_log "$d"
  contains "Photon_Save_File=opt.ph overrides the scene's save_file \"mirror.ph\"" "$d/log.flat"
  checks=$((checks + 1))
  [[ -e $d/mirror.ph ]] && fail "$code: the scene's own save_file was written too"
  checks=$((checks + 1))
  [[ $(scheme_of "$d/opt.ph") == "$code" ]] || fail "$code: the map is $(scheme_of "$d/opt.ph")"
  checks=$((checks + 1))
  [[ $(head -c 8 "$d/opt.exact") == PVCEXACT ]] || fail "$code: opt.exact is no exact file"

  povray_run "$PATCHED_POVRAY" "$d.load" "$mirror" Photon_Load_File="$d/opt.ph" || true
  check_rendered "$code load" "$d.load" && same_pixels "$code: shoot and load" "$d" "$d.load"
  povray_run "$PATCHED_POVRAY" "$d.exact" "$mirror" Photon_Load_File="$d/opt.ph" \
    Photon_Load_Exact="$d/opt.exact" || true
  check_rendered "$code load with exact directions" "$d.exact" || true
done

# The scene says tuned16, the option fs264: the option wins, with a warning naming both.
d=$TMP/conflict
povray_run "$PATCHED_POVRAY" "$d" "$(scene mirror tuned16)" Photon_Direction_Code=fs264 \
  Photon_Save_File=opt.ph Photon_Save_Exact=opt.exact || true
check_rendered "conflicting direction_code" "$d" && {
  flat_log "$d"
  contains "Photon_Direction_Code=fs264 overrides the scene's direction_code \"tuned16\"" "$d/log.flat"
  checks=$((checks + 1))
  cmp -s "$d/opt.ph" "$TMP/fs264/opt.ph" || fail "scene tuned16 + option fs264: not the fs264 map"
}

# Any case, in an INI file.
d=$TMP/ini
mkdir -p "$d"
printf 'Photon_Direction_Code=OCT24\nPhoton_Save_File=ini.ph\n' >"$d/opts.ini"
povray_run "$PATCHED_POVRAY" "$d" "$mirror" "$d/opts.ini" || true
check_rendered "options in an INI file" "$d" && {
  checks=$((checks + 1))
  [[ $(scheme_of "$d/ini.ph") == oct24 ]] || fail "OCT24 from an INI file: $(scheme_of "$d/ini.ph")"
}
d=$TMP/scene-case
povray_run "$PATCHED_POVRAY" "$d" "$(scene mirror FS264)" || true
check_rendered "direction_code \"FS264\" in the scene" "$d" && {
  checks=$((checks + 1))
  [[ $(scheme_of "$d/mirror.ph") == fs264 ]] || fail "direction_code FS264: $(scheme_of "$d/mirror.ph")"
}

# An unknown name: one error that lists the choices, no image.
d=$TMP/unknown
set +e
povray_run "$PATCHED_POVRAY" "$d" "$mirror" Photon_Direction_Code=fs265
code=$?
set -e
checks=$((checks + 1))
[[ $code -ne 0 ]] || fail "Photon_Direction_Code=fs265 exited 0"
checks=$((checks + 1))
[[ $(grep -c "Unknown Photon_Direction_Code 'fs265': the choices are \"legacy\", \"fs264\"" "$d/log") -eq 1 ]] ||
  fail "fs265: not one error listing the choices: $(head -c 600 "$d/log")"
checks=$((checks + 1))
[[ -s $d/image.ppm ]] && fail "fs265: an image was written"

# Save and load at once: a parse error.
d=$TMP/both
set +e
povray_run "$PATCHED_POVRAY" "$d" "$mirror" Photon_Save_File=a.ph Photon_Load_File=b.ph
code=$?
set -e
checks=$((checks + 1))
[[ $code -ne 0 ]] || fail "Photon_Save_File with Photon_Load_File exited 0"
flat_log "$d"
contains "Photon_Save_File and Photon_Load_File cannot both be given" "$d/log.flat"

# No photons block: one warning, nothing saved, the image rendered.
d=$TMP/nophotons
mkdir -p "$d"
printf 'camera { location <0, 1, -3> look_at 0 }\nlight_source { <2, 4, -3> color rgb 1 }\nsphere { 0, 1 pigment { rgb 1 } }\n' \
  >"$d/plain.pov"
povray_run "$PATCHED_POVRAY" "$d" "$d/plain.pov" Photon_Save_File=x.ph Photon_Direction_Code=fs264 || true
check_rendered "no photons block" "$d" && {
  flat_log "$d"  # POV-Ray wraps its warnings at 80 columns
  checks=$((checks + 1))
  [[ $(grep -o 'The Photon_\* options are ignored: the scene has no photons block' "$d/log.flat" | wc -l) -eq 1 ]] ||
    fail "no photons block: not one warning: $(grep -i photon "$d/log" | head -n 5)"
  checks=$((checks + 1))
  [[ -e $d/x.ph ]] && fail "no photons block: x.ph was written"
}

# Without options: no warning about them.
d=$TMP/plain
povray_run "$PATCHED_POVRAY" "$d" "$mirror" || true
check_rendered "no options" "$d" && {
  checks=$((checks + 1))
  grep -q 'Photon_' "$d/log" && fail "no options, but: $(grep 'Photon_' "$d/log")"
}

finish
