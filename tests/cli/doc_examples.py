"""Runs the ```console blocks of the README and docs/*.md and compares what they print.

A console block is a terminal session: a line "$ COMMAND" (continued on lines starting with
"> ", as the shell's second prompt shows them) and the lines it prints, stdout and stderr
together, until the next "$ " or the end of the block. "..." on a line of its own stands for
any number of lines; "[exit N]" as the last line of a command's output says it exits N (else
it must exit 0). Every block of a page runs in order, in one folder of its own, so a later
block sees the files an earlier one wrote. `povcodec` is the binary under test; the example
scenes' installed folder is the checkout's scenes/, and the folder holds build/povcodec,
build/tests/scene-maps ($SCENE_MAPS), scenes/ and tools/ as a checkout after `tools/dev.sh
test` does; `povray-povcodec` is $PATCHED_POVRAY,
and a page whose blocks need it is skipped (and said so) when that is not set.

  doc_examples.py POVCODEC SRC [PAGE...]     (default: README.md and docs/*.md)
Exit 0 when every command printed what its block says, 1 otherwise.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

SCENES_INSTALLED = "/usr/share/doc/povcodec/examples/scenes"


def blocks(text):
    """The console blocks of a Markdown text: (line number, [lines])."""
    out, inside, start, lines = [], False, 0, []
    for n, line in enumerate(text.splitlines(), 1):
        if not inside and line.strip() == "```console":
            inside, start, lines = True, n, []
        elif inside and line.strip() == "```":
            out.append((start, lines))
            inside = False
        elif inside:
            lines.append(line)
    return out


def commands(lines):
    """A block's commands: (command, expected lines, expected exit code)."""
    out = []
    for line in lines:
        if line.startswith("$ "):
            out.append([line[2:], [], 0])
        elif line.startswith("> ") and out and not out[-1][1]:
            out[-1][0] += "\n" + line[2:]
        elif out:
            out[-1][1].append(line)
    for c in out:
        if c[1] and re.fullmatch(r"\[exit \d+\]", c[1][-1].strip()):
            c[2] = int(c[1].pop().strip()[6:-1])
    return out


def matches(expected, actual):
    """expected lines, with "..." for any run of lines, against actual lines."""
    expected = [e.rstrip() for e in expected]
    actual = [a.rstrip() for a in actual]
    memo = {}

    def at(i, j):
        if (i, j) in memo:
            return memo[i, j]
        if i == len(expected):
            r = j == len(actual)
        elif expected[i] == "...":
            r = any(at(i + 1, k) for k in range(j, len(actual) + 1))
        else:
            r = j < len(actual) and expected[i] == actual[j] and at(i + 1, j + 1)
        memo[i, j] = r
        return r

    return at(0, 0)


def main():
    povcodec, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    pages = sys.argv[3:] or [os.path.join(src, "README.md")] + sorted(
        glob.glob(os.path.join(src, "docs", "*.md")))
    patched = os.environ.get("PATCHED_POVRAY", "")
    scene_maps = os.path.abspath(os.environ["SCENE_MAPS"])
    failures = ran = 0
    tmp = tempfile.mkdtemp()
    try:
        bin_dir = os.path.join(tmp, "bin")
        os.mkdir(bin_dir)
        os.symlink(povcodec, os.path.join(bin_dir, "povcodec"))
        if patched and not os.access(patched, os.X_OK):
            print(f"FAIL: PATCHED_POVRAY={patched} is not an executable", file=sys.stderr)
            return 1
        if patched:
            os.symlink(os.path.abspath(patched), os.path.join(bin_dir, "povray-povcodec"))
        home = os.path.join(tmp, "home")
        os.makedirs(os.path.join(home, ".povray", "3.7"))
        open(os.path.join(home, ".povray", "3.7", "povray.conf"), "w").close()
        env = dict(os.environ, PATH=bin_dir + ":" + os.environ["PATH"], HOME=home, LC_ALL="C",
                   COLUMNS="80")
        for page in pages:
            name = os.path.relpath(page, src)
            found = blocks(open(page, encoding="utf-8").read())
            if not found:
                continue
            if not patched and any("povray-povcodec" in l for _, b in found for l in b):
                print(f"{name}: skipped {len(found)} console blocks (they run povray-povcodec; "
                      "set PATCHED_POVRAY)")
                continue
            # A checkout's layout, as the pages' commands name it: build/povcodec, the scene maps
            # `tools/dev.sh test` renders into build/tests/scene-maps, scenes/, tools/.
            work = os.path.join(tmp, re.sub(r"\W", "_", name))
            os.makedirs(os.path.join(work, "build", "tests"))
            os.symlink(povcodec, os.path.join(work, "build", "povcodec"))
            os.symlink(scene_maps, os.path.join(work, "build", "tests", "scene-maps"))
            for d in ("scenes", "tools"):
                os.symlink(os.path.join(src, d), os.path.join(work, d))
            for start, lines in found:
                for command, expected, code in commands(lines):
                    ran += 1
                    run = command.replace(SCENES_INSTALLED, os.path.join(src, "scenes"))
                    p = subprocess.run(["bash", "-c", run], cwd=work, env=env,
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                       timeout=300)
                    actual = p.stdout.decode("utf-8", "replace").splitlines()
                    if p.returncode != code or not matches(expected, actual):
                        failures += 1
                        print(f"FAIL: {name}:{start}: $ {command}\n  exit {p.returncode} "
                              f"(expected {code}); printed:\n" +
                              "\n".join("    " + a for a in actual[:40]), file=sys.stderr)
        print(f"{ran - failures} passed, {failures} failed ({ran} commands)")
    finally:
        shutil.rmtree(tmp)
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
