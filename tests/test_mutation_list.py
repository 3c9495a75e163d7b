"""The curated mutation run (tools/mutate.py, docs/testing.md) stays runnable: each mutation's text occurs
exactly once in its file and its tests exist. Cheap (no mutant is run here; the run itself is on demand)."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).parent.parent


def _mutate():
    spec = importlib.util.spec_from_file_location("mutate", ROOT / "tools" / "mutate.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["mutate"] = module  # dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module


def test_every_mutation_applies_to_the_tree():
    m = _mutate()
    assert m.stale(ROOT) == []
    assert len({x.id for x in m.MUTATIONS}) == len(m.MUTATIONS)


def test_every_mutation_names_tests_that_exist():
    for x in _mutate().MUTATIONS:
        for arg in x.tests:
            if not arg.startswith("-"):
                assert (ROOT / arg.split("::")[0]).is_file(), (x.id, arg)


def test_the_eight_planted_bugs_of_issue_29_are_in_the_run():
    planted = [x.planted for x in _mutate().MUTATIONS if x.planted]
    assert planted.count("survived") == 3 and planted.count("caught") == 5
