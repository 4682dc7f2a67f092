"""Download the Numberbatch vectors, resumably, and verify them before they are used.

The file is streamed to ``<dest>.part``; an interrupted download keeps that part and the
next run resumes it with an HTTP Range request (or starts again when the server ignores it).
Only a verified file is renamed to ``dest``: the whole gzip stream must decompress (its CRC
checks), the first line must be a word2vec ``count dim`` header, and where
``clt_world/data/downloads.sha256`` records a digest for the file name, the SHA-256 must match. A file
that fails verification is deleted, so a partial or corrupt file is never left under ``dest``.
"""

from __future__ import annotations

import gzip
import logging
import os
import zlib
from pathlib import Path

import requests

from clt_world.files import parse_sums, sha256_of
from clt_world.paths import PROJECT_DATA
from harness.knowledge.vectors import VectorSourceError, check_word2vec_header

log = logging.getLogger(__name__)

NUMBERBATCH_URL = "https://conceptnet.s3.amazonaws.com/downloads/2019/numberbatch/numberbatch-en-19.08.txt.gz"
KNOWN_DIGESTS = PROJECT_DATA / "downloads.sha256"
CHUNK = 1 << 20          # bytes per read when verifying
NET_CHUNK = 1 << 16      # bytes per network read: what an interruption can lose


class DownloadError(RuntimeError):
    """The download failed or the file did not verify."""


class DownloadUnavailable(DownloadError):
    """The server could not be reached or answered with an error (offline, say)."""


def recorded_digest(name: str, sums_file: Path = KNOWN_DIGESTS) -> str | None:
    return parse_sums(sums_file).get(name) if sums_file.is_file() else None


def verify_word2vec_gzip(path: Path, expected_sha256: str | None = None) -> tuple[int, int]:
    """``(count, dim)`` of a complete gzip word2vec file, else :class:`DownloadError`."""
    try:
        count, dim = check_word2vec_header(path)
        with gzip.open(path, "rb") as fh:
            while fh.read(CHUNK):
                pass
    except (VectorSourceError, OSError, EOFError, zlib.error) as exc:
        raise DownloadError(f"{path}: not a complete gzip word2vec file ({exc})") from None
    if expected_sha256 is not None:
        actual = sha256_of(path)
        if actual != expected_sha256:
            raise DownloadError(f"{path}: SHA-256 {actual[:16]}... differs from the recorded {expected_sha256[:16]}...")
    return count, dim


def _stream_to(part: Path, url: str, timeout: float, session: requests.Session) -> None:
    offset = part.stat().st_size if part.is_file() else 0
    headers = {"Range": f"bytes={offset}-"} if offset else {}
    try:
        with session.get(url, stream=True, timeout=timeout, headers=headers) as response:
            if response.status_code == 416 and offset:
                log.info("%s: the server has nothing past byte %d; verifying what is there", url, offset)
                return
            if response.status_code == 206 and offset:
                log.info("%s: resuming at byte %d", url, offset)
                mode = "ab"
            elif response.status_code == 200:
                mode = "wb"
            else:
                raise DownloadUnavailable(f"GET {url}: HTTP {response.status_code}; check the URL (--url)")
            with part.open(mode) as fh:
                for chunk in response.iter_content(NET_CHUNK):
                    fh.write(chunk)
    except requests.RequestException as exc:
        size = part.stat().st_size if part.is_file() else 0
        if size:
            raise DownloadUnavailable(f"GET {url}: interrupted after {size} bytes ({type(exc).__name__}); "
                                      f"run the same command again to resume from {part}") from None
        part.unlink(missing_ok=True)
        raise DownloadUnavailable(f"GET {url}: cannot download ({type(exc).__name__}: nothing received); check "
                                  "the network connection (or --url) and run the same command again") from None


def fetch(url: str, dest: Path, *, timeout: float = 60.0, sums_file: Path = KNOWN_DIGESTS,
          session: requests.Session | None = None) -> Path:
    """Download ``url`` to ``dest`` (resuming ``dest.part``), verify it, and only then rename it."""
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    part = dest.with_name(dest.name + ".part")
    _stream_to(part, url, timeout, session or requests.Session())
    try:
        expected = recorded_digest(url.rsplit("/", 1)[-1], sums_file)   # by the published file's name
        count, dim = verify_word2vec_gzip(part, expected)
    except DownloadError:
        part.unlink(missing_ok=True)
        raise
    if expected is None:
        log.warning("no SHA-256 recorded for %s in %s: verified as gzip word2vec only", url, sums_file)
    os.replace(part, dest)
    log.info("%s: %d vectors of %d dimensions", dest, count, dim)
    return dest
