"""The MalmoEnv service an env talks to, chosen as everywhere else in the harness: a mock server
the env starts (and stops) itself, or a running Malmo client at ``host:port``.

``backend`` is ``"mock"``, ``"host:port"``, a :class:`~harness.config.BackendConfig` (its mock
options, or the first of its ``malmo`` addresses), or the same keys as a mapping
(``{"kind": "mock", "mock_clock": "free"}``), checked as a config file's ``backend`` section is.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

from harness.config import BackendConfig, config_from_mapping
from harness.malmo.backends import Address, MockServer, mock_args, parse_address
from harness.malmo.client import MalmoEnvClient

log = logging.getLogger(__name__)

Backend = str | BackendConfig | Mapping[str, Any]


def backend_config(backend: Backend) -> BackendConfig:
    if isinstance(backend, BackendConfig):
        return backend
    if isinstance(backend, Mapping):
        return config_from_mapping({"backend": dict(backend)}, source="the env's backend").backend
    if backend == "mock":
        return BackendConfig()
    try:
        parse_address(backend)
    except ValueError:
        raise ValueError(f"backend: {backend!r} is neither 'mock' nor host:port") from None
    return BackendConfig(kind="malmo", malmo=(backend,))


class Service:
    """One env's service and its client (the mock, if any, starts on first use)."""

    def __init__(self, backend: Backend):
        self.config = backend_config(backend)
        self._mock: MockServer | None = None
        self._client: MalmoEnvClient | None = None

    @property
    def stepped(self) -> bool:
        """Whether the world stands still between Steps (the mock's stepped clock)."""
        return self.config.kind == "mock" and self.config.mock_clock == "stepped"

    @property
    def ticks_per_step(self) -> int | None:
        return self.config.ticks_per_step if self.stepped else None

    def _address(self) -> Address:
        if self.config.kind == "malmo":
            return parse_address(self.config.malmo[0])
        if self._mock is None:
            cfg = self.config
            self._mock = MockServer(cfg.ticks_per_step, cfg.lag_ticks, extra_args=mock_args(cfg))
        return self._mock.address

    def client(self) -> MalmoEnvClient:
        if self._client is None:
            address = self._address()
            cfg = self.config
            self._client = MalmoEnvClient(address.host, address.port, connect_timeout=cfg.connect_timeout_s,
                                          read_timeout=cfg.read_timeout_s, start_timeout=cfg.start_timeout_s)
            self._client.connect()
        return self._client

    def close(self) -> None:
        """Quit the mission, close the connection and stop the mock (each at most once)."""
        client, self._client = self._client, None
        mock, self._mock = self._mock, None
        try:
            if client is not None:
                client.close()
        finally:
            if mock is not None:
                mock.stop()
