"""`clt data fetch numberbatch` against a loopback HTTP server: streaming, resume, verification."""

from __future__ import annotations

import gzip
import hashlib
import random
import re

import pytest

from harness.cli import main
from harness.knowledge.download import DownloadError, fetch
from loopback import Loopback, Reply

RNG = random.Random(0)
ROWS = "".join(f"term{i} " + " ".join(f"{RNG.uniform(-1, 1):.6f}" for _ in range(8)) + "\n" for i in range(20000))
FILE = gzip.compress(("20000 8\n" + ROWS).encode(), mtime=0)   # several network chunks long
URL_PATH = "/downloads/numberbatch-en-19.08.txt.gz"


def ranged(body: bytes, cut_first: int | None = None, honour_range: bool = True):
    """A handler serving ``body`` with Range support; the first answer is cut after ``cut_first`` bytes."""
    state = {"first": True}

    def handle(request) -> Reply:
        match = re.match(r"bytes=(\d+)-", request.headers.get("Range", ""))
        first, state["first"] = state["first"], False
        if match and honour_range:
            start = int(match.group(1))
            reply = Reply(206, body[start:], {"Content-Range": f"bytes {start}-{len(body) - 1}/{len(body)}"})
        else:
            reply = Reply(200, body)
        if first and cut_first is not None:
            reply.send_bytes = cut_first
        return reply
    return handle


def test_download_verified_and_renamed(tmp_path):
    dest = tmp_path / "numberbatch-en-19.08.txt.gz"
    with Loopback(handler=ranged(FILE)) as server:
        assert fetch(server.url + URL_PATH, dest, sums_file=tmp_path / "none") == dest
    assert dest.read_bytes() == FILE and not (tmp_path / (dest.name + ".part")).exists()


@pytest.mark.parametrize("honour_range", [True, False])
def test_interrupted_download_leaves_no_file_and_resumes(tmp_path, honour_range):
    dest = tmp_path / "numberbatch-en-19.08.txt.gz"
    part = tmp_path / (dest.name + ".part")
    with Loopback(handler=ranged(FILE, cut_first=len(FILE) // 3, honour_range=honour_range)) as server:
        with pytest.raises(DownloadError, match="interrupted after .* run the same command again"):
            fetch(server.url + URL_PATH, dest, sums_file=tmp_path / "none")
        kept = part.stat().st_size
        assert not dest.exists() and 0 < kept < len(FILE)
        fetch(server.url + URL_PATH, dest, sums_file=tmp_path / "none")
        ranges = [h.get("Range") for _, h in server.requests]
    assert ranges[0] is None and ranges[1] == f"bytes={kept}-"
    assert dest.read_bytes() == FILE and not part.exists()


@pytest.mark.parametrize("body, message", [
    (b"<html>not here</html>", "not a complete gzip word2vec file"),
    (gzip.compress(b"boat 0.1 0.2\n", mtime=0), "not a word2vec 'count dim' header"),
    (FILE[:-100], "not a complete gzip word2vec file"),
], ids=["an html page", "no count-dim header", "cut short"])
def test_a_bad_file_is_deleted_not_kept(tmp_path, body, message):
    dest = tmp_path / "numberbatch-en-19.08.txt.gz"
    with Loopback(handler=ranged(body)) as server:
        with pytest.raises(DownloadError, match=message):
            fetch(server.url + URL_PATH, dest, sums_file=tmp_path / "none")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("saved_as", ["numberbatch-en-19.08.txt.gz", "my-vectors.gz"])
def test_recorded_sha256_is_checked(tmp_path, saved_as):
    dest = tmp_path / "out" / saved_as        # the digest is the published file's, whatever it is saved as
    sums = tmp_path / "sums"
    sums.write_text(f"{'0' * 64}  numberbatch-en-19.08.txt.gz\n")
    with Loopback(handler=ranged(FILE)) as server:
        with pytest.raises(DownloadError, match="SHA-256 .* differs from the recorded 0000"):
            fetch(server.url + URL_PATH, dest, sums_file=sums)
        assert list(dest.parent.iterdir()) == []
        sums.write_text(f"{hashlib.sha256(FILE).hexdigest()}  numberbatch-en-19.08.txt.gz\n")
        fetch(server.url + URL_PATH, dest, sums_file=sums)
    assert dest.read_bytes() == FILE


def test_http_errors_are_reported(tmp_path):
    with Loopback({}) as server:
        with pytest.raises(DownloadError, match="HTTP 404"):
            fetch(server.url + URL_PATH, tmp_path / "x.txt.gz", sums_file=tmp_path / "none")


def test_cli_fetch_numberbatch(tmp_path, capsys):
    dest = tmp_path / "nb.txt.gz"
    with Loopback(handler=ranged(FILE)) as server:
        assert main(["data", "fetch", "numberbatch", "--url", server.url + URL_PATH, "--dest", str(dest)]) == 0
    assert dest.read_bytes() == FILE
    assert "saved and verified" in capsys.readouterr().out
    with Loopback({}) as server:
        assert main(["data", "fetch", "numberbatch", "--url", server.url + "/missing", "--dest", str(dest) + "2"]) == 3
    assert "HTTP 404" in capsys.readouterr().err


def test_offline_fetch_names_no_part_file_that_does_not_exist(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]          # nothing listens there once the block ends
    dest = tmp_path / "nb.txt.gz"
    with pytest.raises(DownloadError) as err:
        fetch(f"http://127.0.0.1:{port}/numberbatch-en-19.08.txt.gz", dest, sums_file=tmp_path / "none")
    assert "cannot download" in str(err.value) and "check the network" in str(err.value)
    assert ".part" not in str(err.value) and not list(tmp_path.iterdir())
