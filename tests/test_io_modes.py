"""Written files get the mode of an ordinary new file under the user's umask (not
mkstemp's 0600), whichever writer made them."""

import os
import stat

import pytest

from fourbar.io import atomic_write_json, atomic_write_text, write_series_csv
from fourbar.linkages.fourbar import drawing
from fourbar.linkages.fourbar.benchmark import ORIGINAL


@pytest.fixture(params=[0o022, 0o077, 0o002])
def umask(request):
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def mode(p):
    return stat.S_IMODE(os.stat(p).st_mode)


def test_outputs_follow_the_umask(tmp_path, umask):
    want = 0o666 & ~umask  # what open(..., "w") gives a new file
    atomic_write_text(tmp_path / "a.txt", "x\n")
    atomic_write_json(tmp_path / "a.json", {"a": 1})
    write_series_csv(tmp_path / "a.csv", {"t": [0.0, 1.0]}, ["t"])
    with open(tmp_path / "plain.txt", "w") as f:
        f.write("x")
    for name in ("a.txt", "a.json", "a.csv", "plain.txt"):
        assert mode(tmp_path / name) == want, name
    assert want == (0o644, 0o600, 0o664)[(0o022, 0o077, 0o002).index(umask)]


def test_pictures_follow_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        drawing.linkage_figure(tmp_path / "m.png", ORIGINAL)
        drawing.animate_revolution(tmp_path / "m.gif", ORIGINAL, frames=2, dpi=20)
    finally:
        os.umask(old)
    assert mode(tmp_path / "m.png") == 0o644 and mode(tmp_path / "m.gif") == 0o644
