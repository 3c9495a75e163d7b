"""Atomic outputs (issue 14): every command stages each file beside its target and moves all of
them into place at the end; on a full disk, a read-only folder or a bad second target nothing
new is left, and the one-line error names the user's path (never a temporary one, never 'None')."""

import errno
import os
from pathlib import Path

import matplotlib.figure
import pytest

from powerstroke import output
from powerstroke.cli import main


def tree(root: Path) -> set[str]:
    """Every path under ``root``, hidden ones included (a stray temporary would show here)."""
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def one_line(capsys) -> str:
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "Traceback" not in captured.err, captured.err
    assert ".powerstroke-" not in captured.err and not captured.err.rstrip().endswith("None")
    return captured.err.strip()


def full_disk_on_savefig(monkeypatch):
    """A full disk while a figure is saved: half a file is written, then ENOSPC with no file name
    (what matplotlib's backends raise; the old message ended in ': None')."""
    def savefig(self, fname, *args, **kwargs):
        Path(fname).write_bytes(b"\x89PNG partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)


def test_steady_out_on_a_full_disk_leaves_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    full_disk_on_savefig(monkeypatch)
    assert main(["steady", "--velocity", "0", "--out", "r"]) == 2
    assert one_line(capsys) == f"powerstroke: error: cannot write {Path('r/force_velocity.png')}: No space left on device"
    assert tree(tmp_path) == set()  # not the CSV written before the figure, not the folder


def test_run_out_on_a_full_disk_leaves_nothing(tmp_path, monkeypatch, capsys):
    protocol = tmp_path.parent / f"{tmp_path.name}.toml"  # a short run (the written files are what is tested)
    protocol.write_text('[[step]]\nkind = "activate"\nduration = "5 ms"\n'
                        '[[step]]\nkind = "length_step"\namplitude = "-2 nm"\nduration = "0.2 ms"\nrecovery = "2 ms"\n')
    monkeypatch.chdir(tmp_path)
    full_disk_on_savefig(monkeypatch)
    assert main(["run", str(protocol), "--out", "run"]) == 2
    assert one_line(capsys) == f"powerstroke: error: cannot write {Path('run/tension_length.png')}: No space left on device"
    assert tree(tmp_path) == set()


def test_steps_csv_on_a_full_disk_leaves_nothing(tmp_path, monkeypatch, capsys):
    from powerstroke.analysis import table

    def write_csv(path, columns, rows):
        Path(path).write_text("amplitude [nm],dur")  # truncated
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))  # names the temporary file

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(table, "write_csv", write_csv)
    assert main(["steps", "--amplitude", "-2", "--csv", "ladder.csv"]) == 2
    assert one_line(capsys) == "powerstroke: error: cannot write ladder.csv: No space left on device"
    assert tree(tmp_path) == set()


def test_a_failed_rename_restores_what_was_there(tmp_path, monkeypatch, capsys):
    """The second rename fails: the first new file is taken back and the file it replaced restored."""
    out = tmp_path / "r"
    out.mkdir()
    (out / "steady_state.csv").write_text("old table")
    (out / "mine.txt").write_text("keep")
    replace, calls = os.replace, []

    def failing(src, dst):
        calls.append(dst)
        if Path(dst).name == "force_velocity.png":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(src))
        replace(src, dst)

    monkeypatch.setattr(output.os, "replace", failing)
    assert main(["steady", "--velocity", "0", "--out", str(out)]) == 2
    assert one_line(capsys) == f"powerstroke: error: cannot write {out / 'force_velocity.png'}: No space left on device"
    assert (out / "steady_state.csv").read_text() == "old table"
    assert tree(tmp_path) == {"r", str(Path("r/steady_state.csv")), str(Path("r/mine.txt"))}
    assert out / "steady_state.csv" in map(Path, calls)  # the new table had been moved in, then taken back


def test_read_only_out_is_named_by_the_users_path(tmp_path, monkeypatch, capsys):
    out = tmp_path / "locked"
    out.mkdir()
    if os.geteuid() != 0:
        out.chmod(0o555)
    else:  # root ignores the mode bits: refuse as a read-only folder would, with the OS naming the hidden folder
        mkdir = Path.mkdir

        def refusing(self, *args, **kwargs):
            if self.parent == out:
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(self))
            return mkdir(self, *args, **kwargs)

        monkeypatch.setattr(Path, "mkdir", refusing)
    try:
        assert main(["steady", "--velocity", "0", "--out", str(out)]) == 2
    finally:
        out.chmod(0o755)
    assert one_line(capsys) == f"powerstroke: error: cannot write {out / 'steady_state.csv'}: Permission denied"
    assert tree(tmp_path) == {"locked"}


def test_a_bad_second_target_is_refused_before_the_first_is_written(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["steady", "--velocity", "0", "--csv", "ok.csv", "--plot", "nodir/a.png"]) == 2
    assert one_line(capsys) == f"powerstroke: error: --plot {Path('nodir/a.png')}: the folder nodir does not exist"
    assert tree(tmp_path) == set()


def test_reproduce_on_a_full_disk_leaves_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    full_disk_on_savefig(monkeypatch)
    assert main(["reproduce", "--out", "res", "--figure", "4.7"]) == 2
    assert one_line(capsys) == f"powerstroke: error: cannot write {Path('res/fig_4_7.png')}: No space left on device"
    assert tree(tmp_path) == set()


def test_outputs_replace_in_place_when_all_succeed(tmp_path):
    (tmp_path / "a.txt").write_text("old")
    with output.Outputs() as out:
        out.write(tmp_path / "a.txt", lambda tmp: tmp.write_text("new"))
        out.write(tmp_path / "b.txt", lambda tmp: tmp.write_text("b"))
        assert tree(tmp_path) - {"a.txt"}  # staged, hidden, not yet in place
        assert (tmp_path / "a.txt").read_text() == "old"
    assert out.written == [tmp_path / "a.txt", tmp_path / "b.txt"]
    assert tree(tmp_path) == {"a.txt", "b.txt"} and (tmp_path / "a.txt").read_text() == "new"


def test_an_error_that_is_not_an_oserror_also_leaves_nothing(tmp_path):
    with pytest.raises(ZeroDivisionError):
        with output.Outputs() as out:
            folder = out.folder(tmp_path / "new" / "deeper", "--out")
            out.write(folder / "a.txt", lambda tmp: tmp.write_text("a"))
            1 / 0
    assert tree(tmp_path) == set()


def test_a_pipe_is_written_directly_and_stays_a_pipe(tmp_path, capsys):
    """`--csv /dev/stdout` and the like: nothing can be renamed onto a pipe or device."""
    import stat
    import threading

    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)
    got = []
    reader = threading.Thread(target=lambda: got.append(pipe.read_text()), daemon=True)
    reader.start()
    assert main(["steady", "--velocity", "0", "--csv", str(pipe)]) == 0
    reader.join(timeout=60)
    assert got and got[0].startswith("velocity [um/s],")
    assert stat.S_ISFIFO(pipe.stat().st_mode) and tree(tmp_path) == {"pipe"}


def test_a_symbolic_link_keeps_pointing_at_the_new_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("data").mkdir()
    Path("data/table.csv").write_text("old")
    Path("link.csv").symlink_to("data/table.csv")
    assert main(["steady", "--velocity", "0", "--csv", "link.csv"]) == 0
    assert Path("link.csv").is_symlink() and Path("data/table.csv").read_text().startswith("velocity [um/s],")
    assert tree(tmp_path) == {"data", str(Path("data/table.csv")), "link.csv"}


def test_the_same_file_named_twice_is_written_once(tmp_path, capsys):
    out = tmp_path / "r"
    out.mkdir()
    assert main(["steady", "--velocity", "0", "--out", str(out), "--csv", str(out / "steady_state.csv")]) == 0
    assert tree(tmp_path) == {"r", str(Path("r/steady_state.csv")), str(Path("r/force_velocity.png"))}


def test_fit_out_leaves_nothing_on_a_full_disk(tmp_path, monkeypatch, capsys):
    """fit --out writes four files; a full disk at the last of them leaves none, and names the user's path."""
    monkeypatch.chdir(tmp_path)

    def savefig(self, fname, *a, **k):
        Path(fname).write_bytes(b"partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    assert main(["fit", "force-length", "--out", "fits"]) == 2
    err = capsys.readouterr().err
    assert err == f"powerstroke: error: cannot write {Path('fits/residuals_force-length.png')}: No space left on device\n"
    assert list(tmp_path.rglob("*")) == []


def test_fit_out_writes_its_four_files(tmp_path):
    assert main(["fit", "force-length", "--out", str(tmp_path / "f")]) == 0
    assert sorted(p.name for p in (tmp_path / "f").iterdir()) == sorted(
        ["fit_force-length.json", "residuals_force-length.csv", "residuals_force-length.png",
         "parameters_force-length.toml"])
