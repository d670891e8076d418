"""Safe outputs: checked before the work, written atomically, never over an input, default names from file names."""

import os
from pathlib import Path

import pytest

from drina.errors import InputError
from drina.io_safety import atomic_path, check_output, default_output, make_output_folder, safe_stem, write_text_atomic


def test_check_output_refusals(tmp_path):
    inp = tmp_path / "s.yaml"
    inp.write_text("x")
    with pytest.raises(InputError, match="one of the command's inputs"):
        check_output(tmp_path / "." / "s.yaml", inputs=[inp])
    link = tmp_path / "link.yaml"
    link.symlink_to(inp)
    with pytest.raises(InputError, match="one of the command's inputs"):
        check_output(link, inputs=[inp])
    with pytest.raises(InputError, match="is a folder"):
        check_output(tmp_path)
    with pytest.raises(InputError, match="does not exist"):
        check_output(tmp_path / "missing" / "p.json")
    with pytest.raises(InputError, match="not a regular file"):
        check_output("/dev/full")
    assert check_output(tmp_path / "new.json", inputs=[inp]) == tmp_path / "new.json"
    assert not (tmp_path / "new.json").exists() and sorted(os.listdir(tmp_path)) == ["link.yaml", "s.yaml"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes anywhere")
def test_check_output_refuses_a_read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(InputError, match="not writable"):
            check_output(ro / "p.json")
    finally:
        ro.chmod(0o755)


def test_a_failed_write_leaves_the_old_file(tmp_path):
    f = tmp_path / "p.json"
    f.write_text("good")
    with pytest.raises(RuntimeError):
        with atomic_path(f) as tmp:
            tmp.write_text("half")
            raise RuntimeError("disk full")
    assert f.read_text() == "good" and os.listdir(tmp_path) == ["p.json"]
    write_text_atomic(f, "new")
    assert f.read_text() == "new" and os.listdir(tmp_path) == ["p.json"]


def test_atomic_write_keeps_the_suffix_and_the_mode(tmp_path):
    f = tmp_path / "pic.png"
    f.write_text("x")
    f.chmod(0o640)
    with atomic_path(f) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".png"
        tmp.write_text("y")
    assert f.read_text() == "y" and (f.stat().st_mode & 0o777) == 0o640


@pytest.mark.parametrize("name,stem", [("../../x", "x"), ("/etc/passwd", "etc_passwd"), ("a b/c", "a_b_c"),
                                       ("..", "plan"), (".hidden", "hidden")])
def test_safe_stem(name, stem):
    assert safe_stem(name) == stem


def test_default_output_comes_from_the_file_name(tmp_path):
    assert default_output(Path("/somewhere/else/room.yaml"), ".plan.json") == Path("room.plan.json")
    assert default_output("a/b.plan.json", ".png", folder=tmp_path) == tmp_path / "b.png"


def test_make_output_folder(tmp_path):
    assert make_output_folder(tmp_path / "a" / "b").is_dir()
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="is a file"):
        make_output_folder(tmp_path / "f")
