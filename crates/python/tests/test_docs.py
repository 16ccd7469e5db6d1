"""Every Python block of docs/python.md runs (the tutorials are tested as written)."""

import re

import pytest

from conftest import ROOT

DOC = ROOT / "docs/python.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_the_tutorials_have_code():
    assert len(BLOCKS) >= 3


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_tutorial_block_runs(index, capsys):
    exec(compile(BLOCKS[index], f"{DOC}:block{index}", "exec"), {"__name__": "tutorial"})
    assert capsys.readouterr().out.strip(), "a tutorial block prints what it shows"
