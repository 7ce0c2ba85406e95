"""Where a study's runs execute: in-process one after another, or as independent tasks on Dask.

Either way the study runner in the calling process is the one writer of the results file, so a
failed or killed worker never touches stored results. Dask is imported only here. Each run executes
here, with the `RunContext` its study kind gets. Imports go one way: the study runner
(`shoetrib.runner.study`) uses this module, never the reverse.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from shoetrib.inputs.config import PluginTable, StudyConfig, build_plugin
from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.foundation.records import PluginKind
from shoetrib.results.folders import DEFAULT_CACHE_DIR


@dataclass
class RunContext:
    """What a study kind's `execute` gets besides its run config."""

    registry: PluginRegistry
    device: str
    study: StudyConfig
    index: int
    progress: Callable[[float], None] = lambda fraction: None
    cache_dir: Path = DEFAULT_CACHE_DIR
    """Where a study kind keeps the sub-studies it reuses by config hash (micro sweeps, heel contacts)."""

    def plugin(self, table: str, run_config: dict[str, Any], *, entry: int | None = None) -> Any:
        """Build the plugin object a resolved plugin table of this run selects."""
        record = self.registry.get(PluginKind.STUDY_KIND, self.study.kind)
        spec: PluginTable = record.schema[table]
        resolved = run_config[table] if entry is None else run_config[table][entry]
        where = table if entry is None else f"{table}[{entry}]"
        return build_plugin(self.registry, spec.kind, spec.selector, resolved, where=where,
                            file=self.study.path)


@dataclass(frozen=True)
class RunTask:
    """One run to execute: everything a worker process needs, and nothing that cannot be pickled."""

    index: int
    run_config: dict[str, Any]
    study: StudyConfig
    device: str
    cache_dir: Path = DEFAULT_CACHE_DIR


@dataclass
class RunDone:
    """A finished task: its output, or the error that stopped it."""

    task: RunTask
    output: Any = None
    error: BaseException | None = None
    started_utc: str = ""
    wall_s: float = 0.0


def execute_task(task: RunTask, registry=None) -> RunDone:
    """Run one task (in this process or a worker); exceptions come back as data, not as a crash."""
    from shoetrib.results.store import utc_now

    registry = registry or PluginRegistry.default()
    record = registry.get(PluginKind.STUDY_KIND, task.study.kind)
    context = RunContext(registry=registry, device=task.device, study=task.study, index=task.index,
                         cache_dir=task.cache_dir)
    started, clock = utc_now(), time.perf_counter()
    try:
        output = record.execute(task.run_config, context)
    except Exception as error:  # reported with the run's config by the study runner
        return RunDone(task=task, error=error, started_utc=started, wall_s=time.perf_counter() - clock)
    return RunDone(task=task, output=output, started_utc=started, wall_s=time.perf_counter() - clock)


class SerialExecutor:
    """The embedded default: every run in this process, in order."""

    def __init__(self, registry=None):
        self.registry = registry

    def run(self, tasks: list[RunTask]) -> Iterator[RunDone]:
        for task in tasks:
            yield execute_task(task, self.registry)

    def close(self) -> None:
        pass


class DaskExecutor:
    """Runs on a Dask cluster: a local one of `workers` single-threaded processes, or `scheduler`.

    Warp runs a CPU launch on one thread, so one thread per worker process uses the cores fully.
    Plugins are rebuilt in each worker from the installed entry points.
    """

    def __init__(self, *, workers: int | None = None, scheduler: str | None = None):
        from dask.distributed import Client, LocalCluster

        self._cluster = None
        if scheduler:
            self.client = connect_scheduler(Client, scheduler)
        else:
            self._cluster = LocalCluster(n_workers=workers or 2, threads_per_worker=1, processes=True,
                                         dashboard_address=None)
            self.client = Client(self._cluster)

    def run(self, tasks: list[RunTask]) -> Iterator[RunDone]:
        from dask.distributed import as_completed

        futures = {self.client.submit(execute_task, task, pure=False, key=f"run-{task.index}"): task
                   for task in tasks}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as error:  # the worker itself died (killed, out of memory)
                yield RunDone(task=futures[future], error=error)

    def close(self) -> None:
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


SCHEDULER_CONNECT_TIMEOUT_S = 5.0
"""How long `--scheduler` is tried before the study is refused (a scheduler answers in milliseconds)."""


def _probe(address: str) -> None:
    """Open and close a TCP connection to a tcp:// or tls:// scheduler address (OSError if none answers).

    Done before Dask's client is built: a client that never connected still tries to close itself
    when collected, which costs another timeout and prints a traceback.
    """
    import socket

    from distributed.comm.addressing import parse_address, parse_host_port

    scheme, location = parse_address(address)
    if scheme in ("tcp", "tls"):
        host, port = parse_host_port(location)
        with socket.create_connection((host, port), timeout=SCHEDULER_CONNECT_TIMEOUT_S):
            pass


def connect_scheduler(client_class, address: str):
    """A Dask client of the scheduler at `address`, or InputError after a short connect timeout."""
    from shoetrib.foundation.errors import InputError

    valid = "the address of a running Dask scheduler, e.g. tcp://host:8786"
    if not isinstance(address, str) or not address.strip() or "\x00" in address:
        raise InputError("not a scheduler address", key="--scheduler", value=address, valid=valid)
    try:
        _probe(address)
        return client_class(address, timeout=SCHEDULER_CONNECT_TIMEOUT_S)
    except Exception as error:  # whatever stops the connection, it is not a scheduler we can use
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError(f"cannot reach the Dask scheduler within {SCHEDULER_CONNECT_TIMEOUT_S:g} s: {reason}",
                         key="--scheduler", value=address, valid=valid) from None


def make_executor(*, workers: int | None = None, scheduler: str | None = None, registry=None):
    if scheduler or (workers and workers > 1):
        return DaskExecutor(workers=workers, scheduler=scheduler)
    return SerialExecutor(registry)
