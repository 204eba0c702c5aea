"""The one output writer (``oracles.outputs``): a device or FIFO is written through, a symlink is
followed, a folder, socket or block device is refused, temporary files never outlive a failure or a
SIGTERM, modes follow the umask, and several outputs are put in place together or not at all."""

from __future__ import annotations

import os
import signal
import socket
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from oracles.outputs import (
    OutputError,
    OutputSet,
    check_folder,
    check_output,
    new_folder,
    replace_folder,
    write_output,
)
from tests.hostile_tools import ROOT

ROOT_USER = os.geteuid() == 0


def _char_device(path: Path) -> None:
    """A character device like /dev/null (major 1, minor 3) at ``path`` (root only)."""
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))


@pytest.mark.skipif(not ROOT_USER, reason="mknod needs root")
def test_a_character_device_is_written_through_never_renamed_over(tmp_path):
    dev = tmp_path / "null"
    _char_device(dev)
    write_output(dev, "a report\n")
    st = os.lstat(dev)
    assert stat.S_ISCHR(st.st_mode) and os.minor(st.st_rdev) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]


def test_dev_null_itself_survives():
    write_output("/dev/null", "x" * 10_000)
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


def test_a_fifo_with_a_reader_is_written_through_and_without_one_refused_at_once(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    t0 = time.perf_counter()
    with pytest.raises(OutputError, match="no process is reading"):
        check_output(fifo)
    assert time.perf_counter() - t0 < 1.0
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    time.sleep(0.2)
    check_output(fifo)  # held open: the reader waits for the output instead of an end of file
    write_output(fifo, "through the pipe\n")
    reader.join(5)
    assert got == [b"through the pipe\n"] and stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_symlink_is_followed_and_never_replaced(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(target)
    assert write_output(link, "new") == target
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "new" and stat.S_IMODE(target.stat().st_mode) == 0o640  # its mode kept
    with pytest.raises(OutputError, match="symlink"):
        write_output(link, "x", follow_symlinks=False)  # a link where a file of ours belongs
    assert target.read_text() == "new"
    os.mkfifo(tmp_path / "manifest.json")
    with pytest.raises(OutputError, match="a FIFO where a file of ours belongs"):
        write_output(tmp_path / "manifest.json", "x", follow_symlinks=False)


def test_a_dangling_symlink_into_a_missing_folder_is_refused(tmp_path):
    link = tmp_path / "link.json"
    link.symlink_to(tmp_path / "no" / "such" / "file.json")
    with pytest.raises(OutputError, match="does not exist"):
        check_output(link)
    assert link.is_symlink()


def test_a_folder_a_socket_and_a_missing_folder_are_refused(tmp_path):
    sock_path = tmp_path / "s.sock"
    s = socket.socket(socket.AF_UNIX)
    s.bind(str(sock_path))
    try:
        for path, why in ((tmp_path, "folder"), (sock_path, "socket"), (tmp_path / "no" / "x.json", "does not exist")):
            with pytest.raises(OutputError, match=why):
                check_output(path)
    finally:
        s.close()
    with pytest.raises(OutputError, match="not a folder"):
        check_folder("/dev/null", what="--witness-dir")


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_new_files_and_folders_follow_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        p = write_output(tmp_path / "r.json", "{}")
        d = new_folder(tmp_path, prefix=".site.")
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~umask
    assert stat.S_IMODE(d.stat().st_mode) == 0o777 & ~umask


def test_a_failed_write_leaves_every_previous_output_and_no_temporary_file(tmp_path, monkeypatch):
    a, b = tmp_path / "report.json", tmp_path / "w" / "manifest.json"
    b.parent.mkdir()
    a.write_text("old report")
    b.write_text("old manifest")
    real = os.write
    calls = []

    def full(fd, data):
        calls.append(fd)
        if len(calls) > 1:
            raise OSError(28, "No space left on device")
        return real(fd, data)

    monkeypatch.setattr(os, "write", full)
    with pytest.raises(OSError, match="No space"), OutputSet() as out:
        out.stage(b, "new manifest")
        out.stage(a, "new report")
        out.commit()
    monkeypatch.undo()
    assert a.read_text() == "old report" and b.read_text() == "old manifest"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["manifest.json", "report.json", "w"]


def test_a_target_that_became_a_device_is_not_renamed_over(tmp_path):
    out = OutputSet()
    target = tmp_path / "r.json"
    out.stage(target, "x")
    os.mkfifo(target)  # appeared during the run
    with pytest.raises(OutputError, match="became a FIFO"):
        out.commit()
    assert stat.S_ISFIFO(os.lstat(target).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_replace_folder_swaps_atomically_and_leaves_no_old_folder(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    (site / "old.html").write_text("old")
    new = new_folder(tmp_path, prefix=".site.")
    (new / "index.html").write_text("new")
    replace_folder(new, site)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["site"]
    assert sorted(p.name for p in site.iterdir()) == ["index.html"]


def test_sigterm_removes_the_temporary_files_and_folders(tmp_path):
    """A process holding a staged output and a temporary folder, terminated: both are gone."""
    code = f"""
import os, sys, time
sys.path.insert(0, {str(ROOT)!r})
from oracles.outputs import OutputSet, install_signal_handlers, new_folder, Terminated
install_signal_handlers()
out = OutputSet()
out.stage({str(tmp_path / "r.json")!r}, "x" * 100000)
d = new_folder(__import__("pathlib").Path({str(tmp_path)!r}), prefix=".site.")
try:
    print("ready", flush=True)
    time.sleep(60)
except Terminated:
    sys.exit(143)
"""
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    assert any(x.name.startswith(".") for x in tmp_path.iterdir())
    t0 = time.perf_counter()
    p.send_signal(signal.SIGTERM)
    assert p.wait(10) == 143 and time.perf_counter() - t0 < 5
    assert list(tmp_path.iterdir()) == []
