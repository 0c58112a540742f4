#!/usr/bin/python3
"""Writes a copy of a POV-Ray scene whose global photons block honours render_impact.sh's hooks:
tools/photons_hooks.py SCENE.pov OUT.pov; tools/photons_hooks.py --has-hooks SCENE.pov exits 0
when SCENE's code (not its comments or strings) names MapFile, else 1.

POV-Ray resets every photon setting at the start of each `photons { }` block in global_settings
(count, spacing, media, gather: parse.cpp), so a second block appended after a scene cannot
add save_file or save_exact to it: the scene's own block has to carry them. This finds the first
`global_settings { ... photons { ... } ... }` of SCENE (comments and strings skipped) and adds,
before the block's closing brace (so they win over a save_file or load_file the scene names),

    #if (LoadMap) load_file #else save_file #end MapFile
    #ifdef (ExactFile) save_exact ExactFile #end
    #ifdef (LoadExact) load_exact LoadExact #end

with #ifndef defaults for MapFile and LoadMap at the top. Exit 3 with one line naming SCENE when
it has no global photons block in the file itself (one built by a macro or an #include is not
found: add the hooks by hand, README "Render impact").
"""
import re
import sys

HOOKS = ("\n  // render_impact hooks (tools/photons_hooks.py)\n"
         "  #if (LoadMap) load_file #else save_file #end MapFile\n"
         "  #ifdef (ExactFile) save_exact ExactFile #end\n"
         "  #ifdef (LoadExact) load_exact LoadExact #end\n")
DEFAULTS = ('#ifndef (MapFile) #declare MapFile = "photons.ph"; #end\n'
            "#ifndef (LoadMap) #declare LoadMap = 0; #end\n")


IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")


def tokens(text):
    """(kind, start, end, text) of the identifiers ("word") and braces outside comments and
    strings. Block comments nest, as POV-Ray's tokenizer takes them."""
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j + 1
        elif text.startswith("/*", i):
            depth, i = 1, i + 2
            while i < n and depth:
                if text.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif text.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    i += 1
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        elif c.isalpha() or c == "_":
            m = IDENTIFIER.match(text, i)
            yield "word", m.start(), m.end(), m.group()
            i = m.end()
        elif c in "{}":
            yield c, i, i + 1, c
            i += 1
        else:
            i += 1


def insertion_point(text):
    """Offset of the closing brace of the first global photons block, or None."""
    depth = 0
    global_depth = None  # depth inside global_settings' braces
    photons_depth = None  # depth inside its photons block
    expect = None  # the keyword waiting for its '{'
    for kind, start, _, value in tokens(text):
        if kind == "word":
            if value == "global_settings" and global_depth is None:
                expect = "global_settings"
            elif value == "photons" and global_depth is not None and depth == global_depth:
                expect = "photons"
            else:
                expect = None
        elif kind == "{":
            depth += 1
            if expect == "global_settings":
                global_depth = depth
            elif expect == "photons":
                photons_depth = depth
            expect = None
        else:  # "}"
            if photons_depth is not None and depth == photons_depth:
                return start
            if global_depth is not None and depth == global_depth:
                global_depth = None
            depth -= 1
            expect = None
    return None


def main():
    if len(sys.argv) != 3:
        print("usage: tools/photons_hooks.py SCENE.pov OUT.pov | --has-hooks SCENE.pov",
              file=sys.stderr)
        return 2
    check = sys.argv[1] == "--has-hooks"
    scene, out = (sys.argv[2], None) if check else sys.argv[1:]
    try:
        text = open(scene, encoding="latin-1").read()
    except OSError as e:
        print(f"photons_hooks: {scene}: {e.strerror}", file=sys.stderr)
        return 3
    if check:
        return 0 if any(v == "MapFile" for kind, _, _, v in tokens(text) if kind == "word") else 1
    at = insertion_point(text)
    if at is None:
        print(f"photons_hooks: {scene}: no global_settings {{ photons {{ }} }} block in the file "
              "itself to add the hooks to (add them by hand: README, Render impact)",
              file=sys.stderr)
        return 3
    with open(out, "w", encoding="latin-1") as f:
        f.write(DEFAULTS + text[:at] + HOOKS + text[at:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
