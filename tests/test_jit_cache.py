"""The numba cache folders: one per version of the compiled sources, old ones pruned."""

import os

from powerstroke._jit import KEEP_CACHES, prune_caches


def _folders(root, n):
    made = []
    for i in range(n):
        f = root / f"numba-{i:016x}"
        f.mkdir()
        (f / "x.nbi").write_text("cache")
        os.utime(f, (1_000_000 + i, 1_000_000 + i))  # folder i used at time i: higher = more recent
        made.append(f)
    return made


def test_prune_keeps_the_most_recently_used_and_the_current(tmp_path):
    made = _folders(tmp_path, 6)
    current = made[0]  # the oldest on disk, but the one this process uses
    removed = prune_caches(current, keep=3)
    left = sorted(f.name for f in tmp_path.iterdir())
    # current is touched first, so it counts as the most recent; then the two newest others stay
    assert left == sorted([made[0].name, made[5].name, made[4].name])
    assert sorted(removed) == sorted([made[1], made[2], made[3]])


def test_prune_leaves_other_folders_alone(tmp_path):
    (tmp_path / "notes").mkdir()
    made = _folders(tmp_path, KEEP_CACHES + 2)
    prune_caches(tmp_path / "numba-new", keep=KEEP_CACHES)
    assert (tmp_path / "notes").is_dir()
    assert (tmp_path / "numba-new").is_dir()  # created on first use
    assert sum(f.name.startswith("numba-") for f in tmp_path.iterdir()) == KEEP_CACHES
    assert made[-1].is_dir()
