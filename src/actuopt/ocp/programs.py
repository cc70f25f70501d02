"""Each configuration's built program, built once per process
(:func:`~actuopt.ocp.transcription.base.built_once`)."""

from __future__ import annotations

from actuopt.ocp.planar import build_transcription, task_for
from actuopt.ocp.transcription import TRANSCRIPTIONS, Transcription
from actuopt.ocp.transcription.base import built_once


def transcription_for(config) -> Transcription:
    """The built program for this configuration's structure: configurations that differ
    only in numbers share it."""
    task = task_for(config)
    build = (build_transcription if config.leg.base == "planar"
             else TRANSCRIPTIONS[config.task.transcription])
    return built_once(task, lambda: build(task, config.task.intervals))
