"""Tasks: what the leg must do, as an optimal control problem."""

from actuopt.task.jump import TASK_PARAMETERS, JumpTask, leg_model

__all__ = ["TASK_PARAMETERS", "JumpTask", "leg_model"]
