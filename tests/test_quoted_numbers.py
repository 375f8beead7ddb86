"""The numbers README.md and docs/ quote from runs are what their stored results give.

``tools/quoted_numbers.py`` writes every marked block (``<!-- quoted:NAME ... -->``) from
the stored results in ``docs/quoted/``; these tests hold the markdown to them without
running anything (about a second). That the cheap runs still give the stored results is
``python tools/quoted_numbers.py check --cheap`` (a step of ``.ci/run``); the studies and long
runs are re-run by ``python tools/quoted_numbers.py write --all``.
"""

import importlib.util
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def qn():
    spec = importlib.util.spec_from_file_location("quoted_numbers", ROOT / "tools" / "quoted_numbers.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["quoted_numbers"] = module  # its dataclasses look their module up
    try:
        spec.loader.exec_module(module)
        yield module
    finally:
        del sys.modules["quoted_numbers"]


@pytest.fixture(scope="module")
def rendered(qn):
    return qn.render_all(qn.Sources(qn.load_runs()))


def test_every_block_is_what_its_stored_results_give(qn, rendered):
    assert qn.compare(rendered) == []


def test_the_stored_runs_are_exactly_those_the_blocks_quote(qn):
    assert sorted(qn.load_runs()) == sorted(qn.ALL_COMMANDS)
    assert set(qn.CHEAP) <= set(qn.ALL_COMMANDS)


def test_every_block_name_is_in_the_markdown_with_its_command(qn):
    found = {}
    for path in qn.markdown_files():
        text = path.read_text()
        for b in qn.find_blocks(text, path):
            found.setdefault(b.name, []).append(path)
            assert qn.open_marker(b.name) in text
    assert set(found) == set(qn.BLOCKS)


def _copy_docs(tmp_path):
    (tmp_path / "docs").mkdir()
    shutil.copy(ROOT / "README.md", tmp_path / "README.md")
    for f in (ROOT / "docs").glob("*.md"):
        shutil.copy(f, tmp_path / "docs" / f.name)
    return tmp_path


def test_a_changed_number_in_a_block_fails_the_check(qn, rendered, tmp_path):
    root = _copy_docs(tmp_path)
    readme = root / "README.md"
    block = next(b for b in qn.find_blocks(readme.read_text(), readme) if b.name == "convex-b1")
    number = rendered["convex-b1"].split(" %")[0].split()[-1]  # the Case-3 percentage, e.g. 99.174
    assert number in block.text
    readme.write_text(readme.read_text().replace(number, "97.700", 1))
    problems = qn.compare(rendered, root=root)
    assert len(problems) == 1 and "quoted:convex-b1" in problems[0] and "97.700" in problems[0]
    qn.rewrite(rendered, root=root)
    assert qn.compare(rendered, root=root) == []


def test_a_block_removed_or_unpaired_is_reported(qn, rendered, tmp_path):
    root = _copy_docs(tmp_path)
    readme = root / "README.md"
    text = readme.read_text()
    readme.write_text(text.replace(qn.close_marker("figure-b1") + "\n", "", 1))
    with pytest.raises(SyntaxError, match="figure-b1"):
        qn.compare(rendered, root=root)
    stripped = "\n".join(
        line for line in text.split("\n") if line not in (qn.open_marker("figure-b2"), qn.close_marker("figure-b2"))
    )
    readme.write_text(stripped)
    assert qn.compare(rendered, root=root) == ["block quoted:figure-b2 is in no markdown file"]


def test_a_result_that_changed_is_told_apart(qn):
    stored = qn.load_runs()[qn.CONVEX_C3]
    assert qn.same_result(stored, dict(stored))
    moved = {**stored, "smallest_percent": stored["smallest_percent"] - 0.01}
    assert not qn.same_result(moved, stored)
