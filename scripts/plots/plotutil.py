"""Shared helpers for the DLC plotting scripts in scripts/plots/.

Only what more than one script needs: a headless matplotlib, one error type that the
scripts turn into "PROG: error: FILE: reason" plus exit status 2, the repository root,
and an atomic PNG writer.  Not a script itself.
"""

import io
import os
import json
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402  (after use("Agg"))

# Repository root: scripts/plots/plotutil.py -> ../..
REPO_ROOT = Path(__file__).resolve().parents[2]

DEFAULT_DPI = 100


class InputError(Exception):
    """A missing, unreadable or malformed input file; the message names the file."""


def fail(path, reason):
    """Raise InputError naming `path`."""
    raise InputError("{}: {}".format(path, reason))


def read_text(path, what):
    """The text of `path`, or InputError naming it (missing, a directory, unreadable, not UTF-8)."""
    p = Path(path)
    if not p.exists():
        fail(path, "no such {} file".format(what))
    if p.is_dir():
        fail(path, "is a directory, expected a {} file".format(what))
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        fail(path, "cannot read {} file: {}".format(what, e))


def read_json(path, what):
    """The JSON document in path; InputError naming the file when it is not valid JSON."""
    try:
        return json.loads(read_text(path, what))
    except ValueError as e:
        fail(path, "not valid JSON: {}".format(e))


def run_main(prog, main):
    """Call main(); report InputError (and an unwritable output) as one line, exit status 2."""
    try:
        sys.exit(main())
    except InputError as e:
        print("{}: error: {}".format(prog, e), file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)


def _palette_png(fig, f, dpi):
    """Save `fig` as a 256-colour palette PNG (much smaller for dense scatter plots); needs PIL."""
    from PIL import Image  # python3-pil, a dependency of Debian's python3-matplotlib

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    buf.seek(0)
    with Image.open(buf) as im:
        q = im.convert("RGB").quantize(colors=256, method=Image.MEDIANCUT, dither=Image.NONE)
    q.save(f, format="png", optimize=True)


def save_figure(fig, out, dpi=DEFAULT_DPI, palette=False):
    """Write `fig` to `out` as PNG atomically (temp file in the same directory, then rename).

    palette=True stores 256 colours (if PIL is there), for pictures of many small points.
    """
    out = Path(out)
    directory = out.parent if str(out.parent) else Path(".")
    if not directory.is_dir():
        fail(out, "output directory {} does not exist".format(directory))
    fd, tmp = tempfile.mkstemp(prefix="." + out.name + ".", suffix=".png", dir=str(directory))
    try:
        with os.fdopen(fd, "wb") as f:
            try:
                if not palette:
                    raise ImportError
                _palette_png(fig, f, dpi)
            except ImportError:
                f.seek(0)
                f.truncate()
                fig.savefig(f, format="png", dpi=dpi)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it 0600; give it the usual permissions
        os.replace(tmp, str(out))
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        fail(out, "cannot write picture: {}".format(e))
    finally:
        plt.close(fig)
    return out
