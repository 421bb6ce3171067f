"""Peers for the comparison scripts in bench/: installed into bench/.venv on first use."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def ensure_scipy():
    """Return if numpy and scipy import; else install them into bench/.venv and re-run the
    calling script with that interpreter."""
    try:
        import scipy  # noqa: F401
        return
    except ImportError:
        pass
    venv = os.path.join(HERE, ".venv")
    py = os.path.join(venv, "bin", "python")
    if os.path.abspath(sys.executable) == os.path.abspath(py):
        sys.exit("scipy is still missing inside bench/.venv")
    if not os.path.exists(py):
        subprocess.check_call([sys.executable, "-m", "venv", venv])
    subprocess.check_call([py, "-m", "pip", "install", "--quiet", "numpy", "scipy"])
    os.execv(py, [py] + sys.argv)
