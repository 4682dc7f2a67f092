"""Processes as /proc shows them: who descends from whom, what they run, what they listen on,
and a pytest fixture that ends every process a test started, even when the test fails.

A process is known by (pid, start time), so that a pid the kernel reused for another program is
never signalled.
"""

from __future__ import annotations

import ipaddress
import os
import signal
import subprocess
from pathlib import Path

import pytest

Proc = tuple[int, int]          # (pid, start time in clock ticks since boot)


def _stat(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()     # the fields after the command name


def start_time(pid: int) -> int | None:
    fields = _stat(pid)
    return int(fields[19]) if fields else None


def alive(proc: Proc) -> bool:
    """Still running (not a zombie), and still the same process."""
    fields = _stat(proc[0])
    return fields is not None and fields[0] != "Z" and int(fields[19]) == proc[1]


def cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def descendants(pid: int) -> set[Proc]:
    """Every living process below ``pid`` (children, theirs, ...)."""
    parent = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            fields = _stat(int(entry.name))
            if fields and fields[0] != "Z":
                parent[int(entry.name)] = (int(fields[1]), int(fields[19]))
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, (pp, _) in parent.items() if pp in frontier} - {p for p, _ in found}
        found |= {(p, parent[p][1]) for p in frontier}
    return found


def listening(pids: set[int]) -> list[tuple[int, ipaddress.IPv4Address | ipaddress.IPv6Address, int]]:
    """(pid, address, port) of every TCP socket in LISTEN state that one of ``pids`` holds."""
    owner = {}
    for pid in pids:
        try:
            fds = list(Path(f"/proc/{pid}/fd").iterdir())
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target.startswith("socket:["):
                owner[target[8:-1]] = pid
    out = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            local, state, inode = fields[1], fields[3], fields[9]
            if state != "0A" or inode not in owner:       # 0A: LISTEN
                continue
            address, port = local.split(":")
            raw = b"".join(bytes.fromhex(address[i:i + 8])[::-1] for i in range(0, len(address), 8))
            out.append((owner[inode], ipaddress.ip_address(raw), int(port, 16)))
    return out


def is_loopback(address: ipaddress.IPv4Address | ipaddress.IPv6Address) -> bool:
    mapped = getattr(address, "ipv4_mapped", None)
    return address.is_loopback or (mapped is not None and mapped.is_loopback)


class Started:
    """What a test started; :meth:`end_all` kills it and every process found below it."""

    def __init__(self) -> None:
        self.popens: list[subprocess.Popen] = []
        self.seen: set[Proc] = set()

    def popen(self, argv: list[str], **kwargs) -> subprocess.Popen:
        """``argv`` in a session of its own (its process group is its pid)."""
        proc = subprocess.Popen(argv, start_new_session=True, **kwargs)
        self.popens.append(proc)
        self.seen.add((proc.pid, start_time(proc.pid) or 0))
        return proc

    def tree(self, proc: subprocess.Popen) -> set[Proc]:
        """The process's descendants now (remembered, to be ended however the test ends)."""
        found = descendants(proc.pid)
        self.seen |= found
        return found

    def end_all(self) -> None:
        for proc in self.popens:
            self.seen |= descendants(proc.pid)
        for proc in self.seen:
            if alive(proc):
                try:
                    os.kill(proc[0], signal.SIGKILL)
                except ProcessLookupError:
                    pass
        for proc in self.popens:
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                pass


@pytest.fixture()
def started():
    """Start processes with ``started.popen(argv)``; all of them, and all they started, are gone
    after the test."""
    s = Started()
    try:
        yield s
    finally:
        s.end_all()
