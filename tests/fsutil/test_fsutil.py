"""Input files are checked (regular, size-limited, never blocking) and outputs checked and atomic."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from lrta_mav.errors import InputError
from lrta_mav.fsutil import (
    MAX_NAME_BYTES,
    check_input_file,
    check_output_path,
    read_bytes,
    read_text,
    remove_stale_temps,
    write_atomic,
)


def _msg(fn: object, *args: object, **kw: object) -> str:
    with pytest.raises(InputError) as exc:
        fn(*args, **kw)  # type: ignore[operator]
    assert "\n" not in str(exc.value)
    return str(exc.value)


def test_missing_folder_fifo_device_socket(tmp_path: Path) -> None:
    assert "no such file" in _msg(read_text, tmp_path / "nope.yaml")
    assert "is a folder, not a file" in _msg(read_text, tmp_path)
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    assert "named pipe (FIFO)" in _msg(read_text, fifo)
    assert "character device" in _msg(read_text, "/dev/null")
    sock_path = tmp_path / "s.sock"
    s = socket.socket(socket.AF_UNIX)
    try:
        s.bind(str(sock_path))
        assert "socket" in _msg(read_text, sock_path)
    finally:
        s.close()
    f = tmp_path / "file"
    f.write_text("x")
    assert "a part of the path is not a folder" in _msg(read_text, f / "x.yaml")


@pytest.mark.parametrize("dev", ["/dev/urandom", "/dev/zero"])
def test_devices_are_never_read(dev: str) -> None:
    if not os.path.exists(dev):
        pytest.skip(f"{dev} not present")
    assert "character device" in _msg(read_bytes, dev)
    assert "character device" in _msg(check_input_file, dev)


def test_fifo_never_blocks_in_a_real_process(tmp_path: Path) -> None:
    # no writer ever opens this FIFO: a blocking open() would hang the child forever
    fifo = tmp_path / "m.yaml"
    os.mkfifo(fifo)
    r = subprocess.run([sys.executable, "-m", "lrta_mav", "plan", str(fifo), "-o", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "named pipe (FIFO)" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_size_limit(tmp_path: Path) -> None:
    p = tmp_path / "big.yaml"
    p.write_bytes(b"a" * 2000)
    assert read_bytes(p, max_bytes=2000) == b"a" * 2000
    msg = _msg(read_bytes, p, max_bytes=1999)
    assert "larger than" in msg and str(p) in msg


def test_proc_file_read_bounded() -> None:
    # /proc files report size 0: the reader must stop at the limit, whatever the size says
    if not os.path.exists("/proc/self/maps"):
        pytest.skip("no /proc")
    with pytest.raises(InputError, match="larger than"):
        read_bytes("/proc/self/maps", max_bytes=10)


def test_not_utf8_names_line(tmp_path: Path) -> None:
    p = tmp_path / "x.waypoints"
    p.write_bytes(b"QGC WPL 110\n0\t1\xff\n")
    assert "not a UTF-8 text file (byte 0xff at line 2)" in _msg(read_text, p)


def test_bom_dropped(tmp_path: Path) -> None:
    p = tmp_path / "x.txt"
    p.write_bytes(b"\xef\xbb\xbfQGC WPL 110\n")
    assert read_text(p) == "QGC WPL 110\n"


# -- outputs ---------------------------------------------------------------------------------------

def test_output_path_problems(tmp_path: Path) -> None:
    assert "is a folder" in _msg(check_output_path, tmp_path, field="--plot")
    long_name = "x" * (MAX_NAME_BYTES + 1) + ".png"
    msg = _msg(check_output_path, tmp_path / long_name, field="--plot")
    assert "file name is" in msg and "--plot" in msg
    f = tmp_path / "file"
    f.write_text("x")
    assert "is a file, not a folder" in _msg(check_output_path, f / "sub" / "x.png")
    assert "exists and is not a folder" in _msg(check_output_path, f, folder=True)
    check_output_path(tmp_path / "new" / "deeper" / "x.png")
    assert not (tmp_path / "new").exists()  # the check creates nothing
    assert [p.name for p in tmp_path.iterdir()] == ["file"]


def test_output_in_proc_refused() -> None:
    if not os.path.isdir("/proc/self"):
        pytest.skip("no /proc")
    assert "cannot create files there" in _msg(check_output_path, "/proc/x.png", field="--plot")


def test_write_atomic_error_is_one_line(tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    msg = _msg(write_atomic, f / "x.json", "{}")
    assert "cannot write file" in msg
    if os.path.isdir("/proc/self"):
        assert "cannot write file" in _msg(write_atomic, "/proc/x.png", b"x")


def test_write_atomic_leaves_no_temp_on_failure(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    class Boom(Exception):
        pass

    def bad_fsync(fd: int) -> None:
        raise Boom

    write_atomic(tmp_path / "a.txt", "old")
    monkeypatch.setattr(os, "fsync", bad_fsync)
    with pytest.raises(Boom):
        write_atomic(tmp_path / "a.txt", "new")
    monkeypatch.undo()
    assert (tmp_path / "a.txt").read_text() == "old" and len(list(tmp_path.iterdir())) == 1


def test_remove_stale_temps(tmp_path: Path) -> None:
    dead = int(subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                              text=True).stdout)
    (tmp_path / f".a.waypoints.{dead}.abc123xy.tmp").write_text("x")
    (tmp_path / f".out.{dead}.xyz_1234.tmp").mkdir()
    (tmp_path / f".out.{dead}.xyz_1234.tmp" / "f").write_text("x")
    (tmp_path / f".b.png.{os.getpid()}.abc123xy.tmp").write_text("x")  # a live writer's: kept
    (tmp_path / ".c.png.abc123xy.tmp").write_text("x")  # no pid: only removed when named
    (tmp_path / "keep.tmp").write_text("x")  # not hidden: not ours
    (tmp_path / ".keep").write_text("x")
    removed = remove_stale_temps(tmp_path)
    assert sorted(p.name for p in removed) == [f".a.waypoints.{dead}.abc123xy.tmp", f".out.{dead}.xyz_1234.tmp"]
    assert [p.name for p in remove_stale_temps(tmp_path, {"c.png"})] == [".c.png.abc123xy.tmp"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [f".b.png.{os.getpid()}.abc123xy.tmp", ".keep",
                                                          "keep.tmp"]


def test_tlog_like_reader_uses_the_check(tmp_path: Path) -> None:
    # the check is usable by readers that open files themselves (pymavlink)
    code = textwrap.dedent(f"""
        from lrta_mav.fsutil import check_input_file
        print(check_input_file({str(tmp_path / 'x.tlog')!r}).st_size)
    """)
    (tmp_path / "x.tlog").write_bytes(b"\x00" * 10)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.stdout.strip() == "10"
