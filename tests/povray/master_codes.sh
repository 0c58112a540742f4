# The patched POV-Ray master's FS264 and Oct24 codes (tools/povray/master/, written into
# POV-Ray's own tree) are povcodec's bit for bit: tools/povray/master/codes_check.cpp, linked
# against the patched tree's core/lighting/photondirection.cpp compiled with that tree's own
# flags (POV-Ray's defaults: -O3 -ffast-math -march=native) and against povcodec's library,
# compares the encodes with fs264-nearest and oct24 on every code centre, cell edges and one
# ulp either side, special inputs and 10^6 random directions, and the decodes of every code.
# Skipped (77) without $POVRAY_MASTER_PATCHED (tools/dev.sh povray-master prints it).
source "$SRC/tests/lib.sh"
if [[ -z ${POVRAY_MASTER_PATCHED:-} ]]; then
  echo "skipped: no patched POV-Ray master (export POVRAY_MASTER_PATCHED=\$(tools/dev.sh povray-master | tail -n 1))"
  exit 77
fi
tree=$(cd "$(dirname "$POVRAY_MASTER_PATCHED")/.." && pwd)
codec=$tree/source/core/lighting/photondirection.cpp
[[ -f $codec ]] || { echo "FAIL: $codec is missing: is $POVRAY_MASTER_PATCHED the patched build?" >&2; exit 1; }
build=$(cd "$(dirname "$POVCODEC")/../.." && pwd)
lib=$build/src/core/libpovcodec_core.a
[[ -f $lib ]] || { echo "FAIL: no $lib beside $POVCODEC" >&2; exit 1; }

# The compiler flags the tree's source/Makefile compiles POV-Ray's files with.
flags=$(make -s --no-print-directory -C "$tree/source" -f Makefile -f - print-pov-flags <<'MAKEEOF'
print-pov-flags:
	@echo $(DEFS) $(DEFAULT_INCLUDES) $(INCLUDES) $(AM_CPPFLAGS) $(CPPFLAGS) $(AM_CXXFLAGS) $(CXXFLAGS)
MAKEEOF
)
echo "POV-Ray's flags: $flags"
checks=$((checks + 1))
(cd "$tree/source" && g++ $flags -c core/lighting/photondirection.cpp -o "$TMP/photondirection.o" &&
  g++ $flags -c "$SRC/tools/povray/master/codes_pov.cpp" -o "$TMP/codes_pov.o") 2>"$TMP/cc.err" ||
  { fail "compiling the patched tree's codec: $(head -c 800 "$TMP/cc.err")"; finish; exit 1; }
checks=$((checks + 1))
g++ -std=c++2b -O2 -I"$SRC/src/core/include" "$SRC/tools/povray/master/codes_check.cpp" \
  "$TMP/photondirection.o" "$TMP/codes_pov.o" "$lib" -lz $(pkg-config --libs libisal) -pthread \
  -o "$TMP/codes_check" 2>"$TMP/cc.err" ||
  { fail "building codes_check: $(head -c 800 "$TMP/cc.err")"; finish; exit 1; }

expect 0 "$TMP/codes_check"
cat "$TMP/out"
contains '^all the same$' "$TMP/out"
contains '^fs264 encode, 10\^6 random directions .*: 1100000 inputs, 0 differ$' "$TMP/out"
contains '^oct24 encode, every code centre: 16769025 inputs, 0 differ$' "$TMP/out"
contains '^fs264 decode of every code .*: 65536 inputs, 0 differ$' "$TMP/out"
finish
