# The checks of the Photon_* options that the 3.7 series (tests/povray/patched_options.sh) and
# the master series (tests/povray/master_options.sh) share, sourced after the build's helpers
# (patched_povray.sh or tools/povray/master/test_lib.sh, whose povray_run it uses).
mirror=$SRC/scenes/mirror.pov

# scheme_of MAP: the scheme povcodec info reads in MAP.
scheme_of() { "$POVCODEC" info --json "$1" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)[0]["scheme"])'; }

# photon_options_checks BINARY CONFLICT CHOICES [SAVE_ARGS...]: the checks on scenes/mirror.pov
# as it is:
#  - Photon_Direction_Code=fs264 / oct24 with Photon_Save_File=opt.ph (and SAVE_ARGS) saves a
#    map in that scheme in $TMP/CODE, with a warning that it overrides the scene's save_file,
#    and not the scene's own mirror.ph; Photon_Load_File of it renders pixel-identical. Then
#    photon_options_after SCHEME DIR is called when the test defines it (DIR holds the shoot);
#  - the scene saying direction_code CONFLICT, the option fs264: the warning naming both, the
#    fs264 map;
#  - OCT24 from an INI file, direction_code "FS264" in the scene;
#  - Photon_Direction_Code=fs265: non-zero, exactly one "Unknown Photon_Direction_Code 'fs265':
#    CHOICES" (a grep pattern), no image;
#  - Photon_Save_File with Photon_Load_File: non-zero, the error;
#  - a scene without a photons block: one warning, no map saved;
#  - no options: no Photon_ message ($TMP/plain holds that render and its mirror.ph).
photon_options_checks() {
  local bin=$1 conflict=$2 choices=$3 d scheme
  shift 3
  for scheme in fs264 oct24; do
    d=$TMP/$scheme
    povray_run "$bin" "$d" "$mirror" Photon_Direction_Code=$scheme Photon_Save_File=opt.ph "$@" || true
    check_rendered "$scheme shoot" "$d" || continue
    flat_log "$d"
    contains "Photon_Save_File=opt.ph overrides the scene's save_file \"mirror.ph\"" "$d/log.flat"
    checks=$((checks + 1))
    [[ -e $d/mirror.ph ]] && fail "$scheme: the scene's own save_file was written too"
    checks=$((checks + 1))
    [[ $(scheme_of "$d/opt.ph") == "$scheme" ]] || fail "$scheme: the map is $(scheme_of "$d/opt.ph")"

    povray_run "$bin" "$d.load" "$mirror" Photon_Load_File="$d/opt.ph" || true
    check_rendered "$scheme load" "$d.load" && same_pixels "$scheme: shoot and load" "$d" "$d.load"
    if declare -F photon_options_after >/dev/null; then photon_options_after "$scheme" "$d"; fi
  done

  # The scene says CONFLICT, the option fs264: the option wins, with a warning naming both.
  d=$TMP/conflict
  povray_run "$bin" "$d" "$(scene mirror "$conflict")" Photon_Direction_Code=fs264 Photon_Save_File=opt.ph "$@" ||
    true
  if check_rendered "conflicting direction_code" "$d"; then
    flat_log "$d"
    contains "Photon_Direction_Code=fs264 overrides the scene's direction_code \"$conflict\"" "$d/log.flat"
    checks=$((checks + 1))
    cmp -s "$d/opt.ph" "$TMP/fs264/opt.ph" || fail "scene $conflict + option fs264: not the fs264 map"
  fi

  # Any case, in an INI file and in the scene.
  d=$TMP/ini
  mkdir -p "$d"
  printf 'Photon_Direction_Code=OCT24\nPhoton_Save_File=ini.ph\n' >"$d/opts.ini"
  povray_run "$bin" "$d" "$mirror" "$d/opts.ini" || true
  if check_rendered "options in an INI file" "$d"; then
    checks=$((checks + 1))
    [[ $(scheme_of "$d/ini.ph") == oct24 ]] || fail "OCT24 from an INI file: $(scheme_of "$d/ini.ph")"
  fi
  d=$TMP/scene-case
  povray_run "$bin" "$d" "$(scene mirror FS264)" || true
  if check_rendered "direction_code \"FS264\" in the scene" "$d"; then
    checks=$((checks + 1))
    [[ $(scheme_of "$d/mirror.ph") == fs264 ]] || fail "direction_code FS264: $(scheme_of "$d/mirror.ph")"
  fi

  # An unknown name: one error that lists the choices, no image.
  d=$TMP/unknown
  povray_refuses "Photon_Direction_Code=fs265" "$bin" "$d" "$mirror" Photon_Direction_Code=fs265
  checks=$((checks + 1))
  [[ $(grep -c "Unknown Photon_Direction_Code 'fs265': $choices" "$d/log") -eq 1 ]] ||
    fail "fs265: not one error listing the choices: $(head -c 600 "$d/log")"
  checks=$((checks + 1))
  [[ -s $d/image.ppm ]] && fail "fs265: an image was written"

  # Save and load at once: a parse error.
  d=$TMP/both
  povray_refuses "Photon_Save_File with Photon_Load_File" "$bin" "$d" "$mirror" Photon_Save_File=a.ph Photon_Load_File=b.ph
  contains "Photon_Save_File and Photon_Load_File cannot both be given" "$d/log.flat"

  # No photons block: one warning, nothing saved, the image rendered.
  d=$TMP/nophotons
  mkdir -p "$d"
  printf 'camera { location <0, 1, -3> look_at 0 }\nlight_source { <2, 4, -3> color rgb 1 }\nsphere { 0, 1 pigment { rgb 1 } }\n' \
    >"$d/plain.pov"
  povray_run "$bin" "$d" "$d/plain.pov" Photon_Save_File=x.ph Photon_Direction_Code=fs264 || true
  if check_rendered "no photons block" "$d"; then
    flat_log "$d"
    checks=$((checks + 1))
    [[ $(grep -o 'The Photon_\* options are ignored: the scene has no photons block' "$d/log.flat" | wc -l) -eq 1 ]] ||
      fail "no photons block: not one warning: $(grep -i photon "$d/log" | head -n 5)"
    checks=$((checks + 1))
    [[ -e $d/x.ph ]] && fail "no photons block: x.ph was written"
  fi

  # Without options: no message about them.
  d=$TMP/plain
  povray_run "$bin" "$d" "$mirror" || true
  if check_rendered "no options" "$d"; then
    checks=$((checks + 1))
    grep -q 'Photon_' "$d/log" && fail "no options, but: $(grep 'Photon_' "$d/log")"
  fi
  return 0
}
