"""The jump on a free planar body (``leg.base = "planar"``): the task (:mod:`.task`),
its parameter vector (:mod:`.parameters`), its multi-phase transcription
(:mod:`.transcription`) and initial guesses (:mod:`.guess`)."""

from __future__ import annotations


def task_for(config):
    """The task of ``config``: a :class:`~actuopt.ocp.task.JumpTask` on the rail, a
    :class:`~actuopt.ocp.planar.task.PlanarTask` on the planar base."""
    if config.leg.base == "planar":
        from actuopt.ocp.planar.task import PlanarTask

        return PlanarTask(config)
    from actuopt.ocp.task import JumpTask

    return JumpTask(config)


def build_transcription(task, intervals: int):
    """The planar program of ``task``."""
    from actuopt.ocp.planar.transcription import PlanarTranscription

    return PlanarTranscription(task, intervals)
