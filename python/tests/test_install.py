"""The package installs offline into a fresh venv over Debian's numpy and Pillow, as docs/python.md
says, and the installed copy reads a corpus."""
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]


def test_pip_installs_offline_into_a_system_site_packages_venv(tmp_path, native):
    source = tmp_path / "source"
    # A copy: pip builds in the source folder (build/, *.egg-info), which stays clean this way.
    shutil.copytree(PACKAGE, source, ignore=shutil.ignore_patterns("tests", "__pycache__", "build", "*.egg-info"))
    venv = tmp_path / "venv"
    # --without-pip: the venv runs Debian's pip from the system site packages rather than installing
    # a copy of it first (most of the time of this test otherwise).
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv], check=True)
    python = venv / "bin" / "python"
    pip = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--quiet", source],
                         capture_output=True, text=True)
    assert pip.returncode == 0, pip.stderr
    script = ("import handforge, importlib.metadata as m, sys\n"
              "print(handforge.__file__)\n"
              "print(m.version('handforge'))\n"
              "print(handforge.Dataset(sys.argv[1])[0]['id'])\n")
    done = subprocess.run([python, "-c", script, native], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    location, version, first = done.stdout.split()
    declared = tomllib.loads((PACKAGE / "pyproject.toml").read_text())["project"]["version"]
    assert Path(location).is_relative_to(venv) and version == declared and first == "00000000"
