"""A study kind that takes a while per run, for the kill-and-resume test (run as a script)."""

from __future__ import annotations

import sys
import time

import numpy as np

from shoetrib.inputs.config import INTEGER, NUMBER, Field, Table
from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.foundation.plugin_registry import PluginRegistry, make_plugin_manager
from shoetrib.foundation.records import StudyKindRecord
from shoetrib.results.output import RunOutput, Series
from shoetrib.runner.study import run_study

SETTINGS = Table((Field("value", NUMBER, "a number"), Field("delay_s", NUMBER, "sleep per run", default=0.2),
                  Field("samples", INTEGER, "series length", default=10000)))


def execute(run_config, context):
    settings = run_config["settings"]
    time.sleep(settings["delay_s"])
    output = RunOutput()
    t = np.linspace(0.0, 1.0, settings["samples"])
    output.series["signal"] = Series(time=t, value=settings["value"] * np.sin(t), unit="N")
    output.scalar("value", settings["value"], "N")
    return output


class SlowStudyPlugin:
    @hookimpl
    def shoetrib_study_kinds(self):
        return [StudyKindRecord(name="slow", description="sleeps, then writes a series",
                                schema={"settings": SETTINGS}, expand=None, execute=execute)]


def registry() -> PluginRegistry:
    return PluginRegistry(make_plugin_manager(plugins=[SlowStudyPlugin()]))


def study(run_count: int, delay_s: float) -> dict:
    return {"study": {"kind": "slow", "name": "slow"}, "settings": {"delay_s": delay_s},
            "sweep": {"settings.value": [float(v) for v in range(run_count)]}}


if __name__ == "__main__":
    output, run_count, delay = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    run_study(study(run_count, delay), output=output, registry=registry(), resume=True)
