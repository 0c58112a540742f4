"""The output rule of povcodec (src/core/include/povcodec/io/output_file.h) for the tools'
Python scripts: a file appears whole or not at all, never over one of the inputs.

    with output_path(OUT, inputs=[CSV]) as tmp:
        fig.savefig(tmp, format="png")

writes to a short-named temporary file beside OUT's target (symbolic links followed, as cp
does), keeps an existing OUT's mode, and renames it over OUT only when the block succeeds; on an
exception (KeyboardInterrupt included) the temporary file is removed. OUT is then a new file:
other hard links to the old OUT keep the old contents. '-' and non-regular files are refused
(these scripts write image files and maps)."""
import contextlib
import os
import stat
import sys
import tempfile


@contextlib.contextmanager
def output_path(path, inputs=()):
    target = os.path.realpath(path)
    for name in inputs:
        if name != "-" and os.path.exists(name) and os.path.exists(target) and \
                os.path.samefile(name, target):
            sys.exit(f"{os.path.basename(sys.argv[0])}: {path}: is the input file {name}; "
                     "nothing written")
    mode = None
    if os.path.exists(target):
        st = os.stat(target)
        if not stat.S_ISREG(st.st_mode):
            sys.exit(f"{os.path.basename(sys.argv[0])}: {path}: not a regular file")
        mode = stat.S_IMODE(st.st_mode)
    fd, tmp = tempfile.mkstemp(prefix=".povcodec-", suffix=".tmp",
                               dir=os.path.dirname(target) or ".")
    os.close(fd)
    try:
        if mode is None:  # mkstemp makes 0600: a new file gets 0666 less the umask
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(tmp, mode)
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
