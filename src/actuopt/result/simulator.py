"""The simulator part of a result: the plan replayed in MuJoCo, beside the check's own
two replays (``simulator.replay``, the physical convention; empty otherwise)."""

from __future__ import annotations

from dataclasses import dataclass

from actuopt.result.fields import declared

# Why a design of the seed convention has no MuJoCo replay (its status).
SEED_STATUS = ("none: the seed convention's torques act on absolute angles and its rotors "
               "spin at (g+1)·rate; no MuJoCo joint carries them")
# Why a design with a ratio profile has none: a MuJoCo joint's gear and armature are
# constants of the model.
PROFILE_STATUS = ("none: a ratio profile varies the gear and the armature Jr·g(θ)² along "
                  "the stroke; a MuJoCo joint's gear and armature are constant")
# Why a design on the planar base has none: the MuJoCo export is the rail's leg.
PLANAR_STATUS = ("none: the MuJoCo export is the leg on its rail; the planar base's plan "
                 "is checked by actuopt's own hybrid replays")


@dataclass
class Simulator:
    """The MuJoCo replay of a design's plan (``actuopt.simulator``, docs/theory/simulator.md)."""

    mujoco_height_m: float = declared(report=True, unit="m", doc=(
        "height of the MuJoCo replay of the kind that passed actuopt's check "
        "(mujoco_replay), the foot's height plus vz²/2g at the plan's takeoff time"))
    mujoco_error: float = declared(report=True, doc=(
        "relative error of the optimizer's height against mujoco_height_m (held on the "
        "plan: the larger of that and the feedback's share of the work)"))
    mujoco_replay: str = declared("", doc=(
        "which MuJoCo replay mujoco_height_m is: open_loop or tracked (the kind that "
        "passed actuopt's check; tracked where neither did)"))
    mujoco_open_loop_height_m: float = declared(
        unit="m", doc="height of the MuJoCo replay under the plan's torques alone (empty "
        "where it is not mujoco_replay and simulator.both_replays is false)")
    mujoco_tracked_height_m: float = declared(
        unit="m", doc="height of the MuJoCo replay held on the plan by the check's feedback "
        "(empty where it is not run, as the open loop's)")
    mujoco_feedback_energy: float = declared(
        doc="the held MuJoCo replay's feedback work over the planned torques' gross work")
    mujoco_takeoff_time_s: float = declared(report=True, unit="s", doc=(
        "when the foot leaves MuJoCo's ground for good (the replay of mujoco_replay; the "
        "plan's stance time if it is still on it then)"))
    mujoco_peak_foot_force_n: float = declared(report=True, unit="N", doc=(
        "peak contact force of the touchdown in MuJoCo (the pad's frequency and damping, "
        "the motors passive), beside peak_ground_force_n"))
    mujoco_hip_peak_input_torque_nm: float = declared(report=True, unit="N*m at the motor", doc=(
        "peak torque on the hip gearbox's input in MuJoCo's touchdown, Jr·g·|w'|"))
    mujoco_knee_peak_input_torque_nm: float = declared(unit="N*m at the motor", doc=(
        "peak torque on the knee gearbox's input in MuJoCo's touchdown"))
    mujoco_status: str = declared("", report=True, doc=(
        "how the MuJoCo replay ended ('ok', or why there is none)"))
    mujoco_time_s: float = declared(unit="s", doc="time spent on the MuJoCo replays")
