"""The bad-input corpus (issue 14, item 6): every case in tests/corpus/*.toml is run through
``powerstroke.cli.main`` in an empty temporary folder holding only the case's own files.

Each must be refused as a user error: exit code 2, exactly one stderr line that starts with
"powerstroke: error: ", names the file, key or option (the case's ``names``) and says what is
wrong and what is allowed (the case's ``fragment``); no traceback, nothing on stdout, and nothing
new written (the folder's listing is the same before and after).

The cases are data: tests/corpus/cli.toml (every sub-command's options), protocols.toml
(TOML and JSON protocol files and length traces), data.toml (``fit --data`` files) and
params.toml (``--params`` files). Each file's header says what its keys mean.
"""

import tomllib
from pathlib import Path

import pytest

from powerstroke.cli import main

CORPUS = Path(__file__).parent / "corpus"
CATEGORIES = ("cli", "protocols", "data", "params")


def _cases():
    for category in CATEGORIES:
        for case in tomllib.loads((CORPUS / f"{category}.toml").read_text(encoding="utf-8"))["case"]:
            yield pytest.param(case, id=f"{category}:{case['id']}")


CASES = list(_cases())


def _listing(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def test_the_corpus_holds_at_least_150_distinct_cases():
    ids = [p.id for p in CASES]
    assert len(ids) >= 150 and len(set(ids)) == len(ids)


@pytest.mark.parametrize("case", CASES)
def test_bad_input_is_refused_in_one_line_and_nothing_is_written(case, tmp_path, monkeypatch, capsys):
    for name, text in case.get("files", {}).items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)  # "o/summary.json": a folder holding a file
        (tmp_path / name).write_text(text, encoding="utf-8")
    for name, text in case.get("latin1", {}).items():
        (tmp_path / name).write_text(text, encoding="latin-1")  # not valid UTF-8
    for name in case.get("dirs", []):
        (tmp_path / name).mkdir()
    monkeypatch.chdir(tmp_path)
    before = _listing(tmp_path)
    code = main(case["argv"])
    captured = capsys.readouterr()
    err = captured.err
    assert code == 2, err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert err.startswith("powerstroke: error: ") and "Traceback" not in err, err
    for name in case["names"]:
        assert name in err, (name, err)
    assert case["fragment"] in err, err
    assert captured.out == ""
    assert _listing(tmp_path) == before
