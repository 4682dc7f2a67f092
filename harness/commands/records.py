"""Reading a record for a command: an incomplete one is refused unless ``--partial`` is given."""

from __future__ import annotations

import logging
from pathlib import Path

from harness.config import ConfigError
from harness.malmo.record import Record, RecordError, RecordIncomplete, read_record

log = logging.getLogger(__name__)


def open_record(path: Path, partial: bool) -> Record:
    if not path.is_file():
        raise ConfigError(f"RECORD: {str(path)!r}: no such record file"
                          + (" (it is a directory)" if path.is_dir() else ""))
    try:
        record = read_record(path, partial=partial)
    except RecordIncomplete as exc:
        raise RecordError(f"{exc} (--partial uses them)") from None
    if record.problem:
        log.warning("incomplete record: %s", record.problem)
    return record
