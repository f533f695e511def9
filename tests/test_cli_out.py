"""``--out`` (and ``view``'s ``--screenshot``/``--movie``) checked before any work: an existing file, or a folder
that cannot be made under a file, is bad input (exit 2, one line naming the path and why), not a traceback
after the work; the Python entry points that take an output path refuse it likewise (SceneError)."""

from pathlib import Path

import pytest

import flexdyn
from flexdyn.analysis.reduce import reduce
from flexdyn.cli import main
from flexdyn.io.paths import output_file, output_folder

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, BLADE = str(EXAMPLES / "weng1992_ex1.toml"), str(EXAMPLES / "twisted_blade.toml")

#: every subcommand that writes a folder, with arguments that would run briefly
FOLDER_COMMANDS = {
    "run": ["run", EX1, "--set", "time.end=0.02"],
    "modes": ["modes", EX1, "--omega", "0:1:2", "--count", "2"],
    "compare": ["compare", EX1, "--set", "time.end=0.02"],
    "study": ["study", EX1, "--model", "beam", "--levels", "3", "--set", "time.end=0.02"],
    "stress": ["stress", "--quick"],
}


@pytest.fixture
def a_file(tmp_path):
    path = tmp_path / "taken.txt"
    path.write_text("not a folder\n")
    return path


def _refused(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err.strip()
    return code, err


@pytest.mark.parametrize("command", sorted(FOLDER_COMMANDS))
def test_out_naming_a_file_is_refused(command, a_file, capsys):
    code, err = _refused(capsys, [*FOLDER_COMMANDS[command], "--out", str(a_file)])
    assert code == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert f"--out: {a_file} exists and is not a folder" in err
    assert a_file.read_text() == "not a folder\n"  # left as it was


@pytest.mark.parametrize("command", sorted(FOLDER_COMMANDS))
def test_out_under_a_file_is_refused(command, a_file, capsys):
    target = a_file / "results"
    code, err = _refused(capsys, [*FOLDER_COMMANDS[command], "--out", str(target)])
    assert code == 2
    assert err == f"flexdyn: --out: cannot create {target}: {a_file} is a file, not a folder"


def test_reduce_out_is_a_file_that_can_be_written(tmp_path, a_file, capsys):
    code, err = _refused(capsys, ["reduce", BLADE, "--out", str(tmp_path)])
    assert code == 2 and err == f"flexdyn: --out: {tmp_path} is a folder (give a file name)"
    code, err = _refused(capsys, ["reduce", BLADE, "--out", str(a_file / "model.npz")])
    assert code == 2 and f"cannot create {a_file / 'model.npz'}: {a_file} is a file, not a folder" in err


@pytest.mark.parametrize("flag", ["--screenshot", "--movie"])
def test_view_outputs_are_checked(flag, tmp_path, a_file, capsys):
    code, err = _refused(capsys, ["view", str(tmp_path), flag, str(tmp_path)])
    assert code == 2 and err == f"flexdyn: {flag}: {tmp_path} is a folder (give a file name)"
    code, err = _refused(capsys, ["view", str(tmp_path), flag, str(a_file / "shot.png")])
    assert code == 2 and f"{a_file} is a file, not a folder" in err


def test_modes_refuses_before_the_sweep(a_file, capsys, monkeypatch):
    """The sweep is not started (it used to run in full and fail at the writing)."""
    from flexdyn.analysis import modes as modes_module

    def no_sweep(*args, **kwargs):
        raise AssertionError("the sweep ran")

    monkeypatch.setattr(modes_module, "_continuation", no_sweep)
    code, err = _refused(capsys, ["modes", EX1, "--omega", "0:1:2", "--out", str(a_file)])
    assert code == 2 and str(a_file) in err


def test_python_entry_points_refuse_a_file(a_file):
    scene = flexdyn.load_scene(EX1, ["time.end=0.02"])
    for call in (lambda: flexdyn.modes(scene, omegas="0:1:2", count=2, out=a_file),
                 lambda: flexdyn.compare(scene, out=a_file),
                 lambda: flexdyn.study(scene, "beam", out=a_file),
                 lambda: flexdyn.stress(quick=True, out=a_file)):
        with pytest.raises(flexdyn.SceneError, match="exists and is not a folder"):
            call()
    with pytest.raises(flexdyn.SceneError, match="is a folder"):
        reduce(flexdyn.load_scene(BLADE), a_file.parent)


def test_paths_that_can_be_written_pass(tmp_path):
    assert output_folder(tmp_path) == tmp_path
    assert output_folder(tmp_path / "a" / "b") == tmp_path / "a" / "b"  # made later, by the writer
    assert not (tmp_path / "a").exists()  # the check creates nothing
    assert output_file(tmp_path / "new" / "model.npz") == tmp_path / "new" / "model.npz"


def test_run_in_python_refuses_a_file_as_out_before_any_work(tmp_path):
    """flexdyn.run(out=<a file>) is a SceneError naming out, not a FileExistsError after the set-up."""
    from flexdyn.errors import SceneError

    target = tmp_path / "a-file"
    target.write_text("")
    scene = flexdyn.load_scene(str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml"),
                               overrides=["time.end=0.1"])
    with pytest.raises(SceneError) as info:
        flexdyn.run(scene, out=target, progress=False)
    assert info.value.key == "out" and "exists and is not a folder" in str(info.value)
