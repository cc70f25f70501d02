"""Static figures (matplotlib, headless) and the stick-figure animation of a jump."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

from actuopt.config import Config  # noqa: E402
from actuopt.config.planar import leg_gears, motors_per_joint  # noqa: E402
from actuopt.model import GRAVITY  # noqa: E402
from actuopt.motor import envelope_polygon  # noqa: E402
from actuopt.result import WARNING_FLAGS, flagged  # noqa: E402
from actuopt.figures.style import save_figure, BOX_SHADE, JOINT_COLOURS, JOINT_MAPS, LINE_SHADE, UNATTAINABLE  # noqa: E402
from actuopt.ocp.task import JumpTask  # noqa: E402
from actuopt.ocp.parameters import model_values


def _joint_names(dof):
    return ["hip"] if dof == 1 else ["hip", "knee"]


def height_curve(table, path, title=""):
    """Height vs gear ratio (paper Fig. 10), failures and flagged designs marked."""
    fig, ax = plt.subplots(figsize=(7, 4))
    ok = table[table["success"]]
    ax.fill_between(ok["hip_ratio"], ok["height_m"], color=JOINT_COLOURS["hip"], alpha=0.25)
    ax.plot(ok["hip_ratio"], ok["height_m"], color=JOINT_COLOURS["hip"], label="optimized")
    if ok["resim_height_m"].notna().any():
        ax.plot(ok["hip_ratio"], ok["resim_height_m"], ":", color="0.3", label="re-simulated (open loop)")
    if ok["refined_height_m"].notna().any():
        ax.plot(ok["hip_ratio"], ok["refined_height_m"], "s", ms=4, color="0.1",
                label="re-solved on a finer mesh")
    unchecked = ok[ok["checked_height_m"].isna()]
    if len(unchecked) and len(unchecked) < len(ok):
        ax.plot(unchecked["hip_ratio"], unchecked["height_m"], ".", color="0.5",
                label="failed the re-simulation check")
    marked = ok[flagged(ok["flags"], WARNING_FLAGS)]
    ax.plot(marked["hip_ratio"], marked["height_m"], "o", mfc="none", color="k",
            label="flagged")
    failed = table[~table["success"]]
    if len(failed):
        ax.plot(failed["hip_ratio"], np.zeros(len(failed)), "x", color="red", label="failed")
    if len(ok):
        best = ok.loc[ok["height_m"].idxmax()]
        ax.annotate(f"best g = {best['hip_ratio']:g}\n{best['height_m']:.3f} m",
                    (best["hip_ratio"], best["height_m"]), textcoords="offset points",
                    xytext=(10, -30))
    ax.set_xlabel("gear ratio")
    ax.set_ylabel("jump height [m]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)


def _grid(table):
    hips = np.sort(table["hip_ratio"].unique())
    knees = np.sort(table["knee_ratio"].unique())
    heights = np.full((len(knees), len(hips)), np.nan)
    for _, row in table[table["success"]].iterrows():
        heights[np.searchsorted(knees, row["knee_ratio"]), np.searchsorted(hips, row["hip_ratio"])] = row["height_m"]
    return hips, knees, heights


def height_map(table, contour_path, surface_path, title=""):
    """Contour map with the equal-ratio line (Fig. 13) and surface (Figs. 12, 14)."""
    hips, knees, heights = _grid(table)
    ok = table[table["success"]]
    best = ok.loc[ok["height_m"].idxmax()] if len(ok) else None
    fig, ax = plt.subplots(figsize=(6.5, 5))
    if len(hips) > 1 and len(knees) > 1:
        filled = ax.contourf(hips, knees, heights, levels=20, cmap="viridis")
        fig.colorbar(filled, ax=ax, label="jump height [m]")
    lo, hi = max(hips.min(), knees.min()), min(hips.max(), knees.max())
    ax.plot([lo, hi], [lo, hi], "k:", label="equal ratios")
    marked = ok[flagged(ok["flags"], WARNING_FLAGS)]
    ax.plot(marked["hip_ratio"], marked["knee_ratio"], "o", mfc="none", color="w", ms=5,
            label="flagged")
    failed = table[~table["success"]]
    ax.plot(failed["hip_ratio"], failed["knee_ratio"], "x", color="red", label="failed")
    unchecked = ok[ok["checked_height_m"].isna()]
    if len(unchecked) and len(unchecked) < len(ok):
        ax.plot(unchecked["hip_ratio"], unchecked["knee_ratio"], ".", color="0.6", ms=3,
                label="failed the re-simulation check")
    if best is not None:
        ax.plot(best["hip_ratio"], best["knee_ratio"], "*", color="orange", ms=14,
                label=f"best ({best['hip_ratio']:g}, {best['knee_ratio']:g}): {best['height_m']:.3f} m")
    ax.set_xlabel("hip gear ratio")
    ax.set_ylabel("knee gear ratio")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="upper right")
    save_figure(fig, contour_path)

    fig = plt.figure(figsize=(7, 5))
    ax = fig.add_subplot(projection="3d")
    hh, kk = np.meshgrid(hips, knees)
    ax.plot_surface(hh, kk, np.nan_to_num(heights), cmap="viridis", edgecolor="none")
    ax.set_xlabel("hip ratio")
    ax.set_ylabel("knee ratio")
    ax.set_zlabel("height [m]")
    ax.set_title(title)
    save_figure(fig, surface_path)


def torque_speed(result, config: Config, path):
    """Each joint's path through its torque-speed plane over the envelope, coloured by time
    (a ratio profile's on the motor side, where the envelope does not move with g)."""
    if config.transmission.varies:
        motor_paths([("ratio profile", result)], config, path)
        return
    task = JumpTask(config)
    motor = task.motor
    names = _joint_names(task.dof)
    # A row per leg (the half-robot's hind, then front); a planar leg that stands for a
    # pair of real legs has two motors at each joint, so its box is theirs.
    rows = leg_gears(config, result.hip_ratio, result.knee_ratio)
    pair = motors_per_joint(config)
    fig, axes = plt.subplots(len(rows), len(names), figsize=(6 * len(names), 4.5 * len(rows)),
                             squeeze=False)
    t = np.asarray(result.trajectory.control_t)
    speeds = np.asarray(result.trajectory.control_joint_speed)
    torques = np.asarray(result.trajectory.controls)
    for row, (leg, gears) in enumerate(rows):
        leg = f"{leg} " if leg else ""
        for j, name in enumerate(names):
            ax, gear, index = axes[row][j], gears[j], row * len(names) + j
            side = motor.joint_side(gear)
            span_w, span_t = side["max_speed"] * 1.15, pair * side["max_torque"] * 1.15
            ax.add_patch(plt.Rectangle((-span_w, -span_t), 2 * span_w, 2 * span_t,
                                       color=UNATTAINABLE))
            w, tau = envelope_polygon(gear, motor, "box")
            ax.fill(w, pair * np.asarray(tau), color=BOX_SHADE, label="box (torque, speed)")
            if config.motor.envelope == "line":
                w, tau = envelope_polygon(gear, motor, "line", task.line_sides[j])
                ax.fill(w, pair * np.asarray(tau), color=LINE_SHADE,
                        label="with the voltage band")
            points = ax.scatter(speeds[index], torques[index], c=t, cmap=JOINT_MAPS[name],
                                s=14, zorder=3)
            fig.colorbar(points, ax=ax, label="time [s]")
            ax.set_xlim(-span_w, span_w)
            ax.set_ylim(-span_t, span_t)
            ax.axhline(0, color="0.5", lw=0.5)
            ax.axvline(0, color="0.5", lw=0.5)
            ax.set_xlabel(f"{leg}{name} speed [rad/s, joint side]")
            ax.set_ylabel(f"{leg}{name} torque [N·m, joint side"
                          + (", two motors]" if pair == 2 else "]"))
            ax.set_title(f"{leg}{name}, gear {gear:g}")
            ax.legend(fontsize=7, loc="lower left")
    save_figure(fig, path)


def motor_paths(designs, config, path):
    """The motor side (``τ_m = u/g``, ``ω_m = g·w``, where the envelope is the same for
    every ratio) of each design in ``designs`` (``[(label, result)]``, side by side),
    a row per joint, coloured by time."""
    motor = config.motor.motor()
    joints = ("hip", "knee")[: config.leg.dof]
    fig, axes = plt.subplots(len(joints), len(designs), figsize=(5.5 * len(designs),
                                                                 4.2 * len(joints)),
                             squeeze=False)
    span_w, span_t = motor.free_speed * 1.15, motor.saturation_torque * 1.15
    for row, joint in enumerate(joints):
        for column, (label, result) in enumerate(designs):
            ax = axes[row][column]
            ax.add_patch(plt.Rectangle((-span_w, -span_t), 2 * span_w, 2 * span_t,
                                       color=UNATTAINABLE))
            ax.fill(*envelope_polygon(1.0, motor, "box"), color=BOX_SHADE)
            if config.motor.envelope == "line":
                ax.fill(*envelope_polygon(1.0, motor, "line", config.line_sides[row]),
                        color=LINE_SHADE)
            series = result.trajectory
            ratio = np.asarray(getattr(series, f"{joint}_ratio_at_node"))
            speed = np.asarray(series.joint_speed)[row] * ratio
            torque = np.asarray(series.torque)[row] / ratio
            points = ax.scatter(speed, torque, c=series.t, cmap=JOINT_MAPS[joint], s=14,
                                zorder=3)
            fig.colorbar(points, ax=ax, label="time [s]")
            ax.set_xlim(-span_w, span_w)
            ax.set_ylim(-span_t, span_t)
            ax.set_xlabel(f"{joint} motor speed [rad/s]")
            ax.set_ylabel(f"{joint} motor torque [N·m]")
            ax.set_title(f"{label}: {result.height_m:.3f} m")
    save_figure(fig, path)


def time_series(result, path):
    """Torques, joint speeds and ground force over the stance (Fig. 16)."""
    dof = np.atleast_2d(result.trajectory.angles).shape[0]
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for j, name in enumerate(_joint_names(dof)):
        colour = JOINT_COLOURS[name]
        axes[0].plot(result.trajectory.t, np.degrees(np.atleast_2d(result.trajectory.angles)[j]), color=colour, label=name)
        axes[1].plot(result.trajectory.control_t, np.atleast_2d(result.trajectory.controls)[j], color=colour, label=name)
        axes[2].plot(result.trajectory.t, np.atleast_2d(result.trajectory.joint_speed)[j], color=colour, label=name)
    axes[3].plot(result.trajectory.ground_force_t, result.trajectory.ground_force, color="0.2")
    axes[0].set_ylabel("angle from\nhorizontal [deg]")
    axes[1].set_ylabel("torque\n[N·m, joint side]")
    axes[2].set_ylabel("speed\n[rad/s, joint side]")
    axes[3].set_ylabel("ground force [N]")
    axes[3].set_xlabel("time in stance [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    knee = f", knee {result.knee_ratio:g}" if dof == 2 else ""
    axes[0].set_title(f"hip {result.hip_ratio:g}{knee}: {result.height_m:.3f} m")
    save_figure(fig, path)


def jump_frames(result, config: Config, fps=30):
    """Leg key points over stance (from the solution) and flight (projectile, frozen pose)."""
    task = JumpTask(config)
    model = task.model
    knee = None if task.dof == 1 else result.knee_ratio
    p = task.parameters(result.hip_ratio, knee)
    mp = model_values(p)
    t_stance = np.asarray(result.trajectory.t)
    frame_t = np.arange(0, t_stance[-1], 1 / fps)
    angles = np.vstack([np.interp(frame_t, t_stance, row) for row in np.atleast_2d(result.trajectory.angles)])
    frames = [np.array(model.points(angles[:, i], 0.0, mp)) for i in range(len(frame_t))]
    vz = max(result.takeoff_velocity_mps, 0.0)
    flight = 2 * vz / GRAVITY
    last = np.array(model.points(np.atleast_2d(result.trajectory.angles)[:, -1], 0.0, mp))
    for s in np.arange(1 / fps, flight, 1 / fps):
        rise = vz * s - 0.5 * GRAVITY * s**2
        frames.append(last + np.array([[0.0], [rise]]))
    return frames + landing_frames(result, model, mp, fps)


def landing_frames(result, model, mp, fps=30):
    """The touchdown and the landing stance to rest, where the design has one."""
    series = getattr(result, "landing").series or {}
    if "stance_t" not in series:
        return []
    t = np.asarray(series["stance_t"])
    angles = np.atleast_2d(series["stance_angles"])
    return [np.array(model.points([np.interp(s, t, row) for row in angles], 0.0, mp))
            for s in np.arange(0, t[-1], 1 / fps)]


def animate_jump(result, config: Config, path, fps=30):
    """Write a GIF of the leg: stance from the solution, then the flight."""
    frames = jump_frames(result, config, fps)
    top = max(f[1].max() for f in frames) + 0.05
    reach = max(np.abs(f[0]).max() for f in frames) + 0.1
    fig, ax = plt.subplots(figsize=(4, 5))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-0.05, top)
    ax.set_aspect("equal")
    ax.axhline(0, color="0.3")
    (leg,) = ax.plot([], [], "-o", color=JOINT_COLOURS["hip"], lw=3)
    (body,) = ax.plot([], [], "s", color="0.2", ms=14)
    label = ax.set_title("")

    def draw(i):
        pts = frames[i]
        leg.set_data(pts[0], pts[1])
        body.set_data([pts[0, 0]], [pts[1, 0]])
        label.set_text(f"height {result.height_m:.3f} m   frame {i + 1}/{len(frames)}")
        return leg, body, label

    movie = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    movie.save(path, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)


def design_figures(result, config: Config, folder: Path, animate=True):
    folder.mkdir(parents=True, exist_ok=True)
    torque_speed(result, config, folder / "torque_speed.png")
    time_series(result, folder / "time_series.png")
    if config.lands:
        from actuopt.figures.landing import landing_series_figure

        landing_series_figure(result, config, folder / "landing.png")
    if config.leg.base == "planar":  # the body and its feet's cones, not the rail's leg
        from actuopt.figures.planar import planar_figures

        planar_figures(result, config, folder, animate)
    elif animate:
        animate_jump(result, config, folder / "jump.gif")


def sweep_figures(sweep, folder: Path, animate=True):
    folder.mkdir(parents=True, exist_ok=True)
    title = sweep.config.name
    table = sweep.table
    if sweep.config.leg.dof == 1 or table["knee_ratio"].nunique() <= 1:
        height_curve(table, folder / "height_vs_ratio.png", title)
    else:
        height_map(table, folder / "height_contour.png", folder / "height_surface.png", title)
    if sweep.config.lands:
        from actuopt.figures.landing import landing_sweep_figures

        landing_sweep_figures(table, sweep.config, folder)
    best = sweep.best
    if best is not None:
        design_figures(best, sweep.config, folder, animate)


__all__ = ["animate_jump", "design_figures", "height_curve", "height_map", "jump_frames",
           "motor_paths", "sweep_figures", "time_series", "torque_speed"]


def selection_curves(curves: dict, path, dof: int = 1):
    """Height vs gear ratio for every motor of ``actuopt select`` (2DoF: the best over
    the knee ratios at each hip ratio); designs that failed their check hollow."""
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for motor, table in curves.items():
        ok = table[table["success"]]
        if dof == 2:
            ok = ok.loc[ok.groupby("hip_ratio")["height_m"].idxmax()]
        line, = ax.plot(ok["hip_ratio"], ok["height_m"], "-", label=motor)
        unchecked = ok[ok["checked_height_m"].isna()]
        ax.plot(unchecked["hip_ratio"], unchecked["height_m"], "o", mfc="none",
                color=line.get_color(), ms=4)
    ax.set_xlabel("hip gear ratio" + (" (best knee ratio at each)" if dof == 2 else ""))
    ax.set_ylabel("jump height [m]")
    ax.set_title("each catalogue actuator, its mass counted (hollow: failed the check)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    save_figure(fig, path)
