"""Figures of a design on the planar base: the body and its legs through the stance and
the flight (snapshots and an animation), and each foot's force against its friction cone.

The flight is drawn as the program models it (:mod:`actuopt.ocp.planar.poses`).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

from actuopt.config import Config  # noqa: E402
from actuopt.figures.style import save_figure  # noqa: E402
from actuopt.model import GRAVITY  # noqa: E402
from actuopt.ocp.planar.poses import flight_poses  # noqa: E402
from actuopt.ocp.planar.poses import jump_poses as outlines_over_jump  # noqa: E402

LEG_COLOURS = ("#c2185b", "#1f77b4")  # hind (or the only leg), front
FEET_NAMES = ("hind", "front")


def jump_poses(result, config: Config, fps: int = 30) -> list[np.ndarray]:
    """Outlines through the stance (the plan's nodes, interpolated at ``fps``) and the
    flight, its last the touchdown."""
    _, outlines = outlines_over_jump(result, config,
                                     lambda end: [*np.arange(0.0, end, 1.0 / fps), end])
    return outlines


def _draw(ax, pose: np.ndarray, legs: int, alpha: float = 1.0):
    """The body's box and each leg (hip, knee, foot) of one outline."""
    box = pose[:, [0, 1, 2, 3, 0]]
    artists = ax.plot(box[0], box[1], "-", color="0.25", lw=2, alpha=alpha)
    for leg in range(legs):
        chain = pose[:, 4 + 3 * leg: 7 + 3 * leg]
        artists += ax.plot(chain[0], chain[1], "-o", color=LEG_COLOURS[leg], lw=2.5, ms=3,
                           alpha=alpha)
    return artists


def _limits(poses):
    x = np.concatenate([p[0] for p in poses])
    z = np.concatenate([p[1] for p in poses])
    return (x.min() - 0.1, x.max() + 0.1), (min(z.min(), 0.0) - 0.05, z.max() + 0.1)


def _title(result, config: Config) -> str:
    part = result.planar
    goal = f"{config.task.measure} {result.height_m:.3f} m"
    knee = f" / {result.knee_ratio:g}" if result.knee_ratio is not None else ""
    return (f"{result.hip_ratio:g}{knee}: {goal}, touchdown pitch "
            f"{part.touchdown_pitch_deg:+.1f}°")


def jump_snapshots(result, config: Config, path, count: int = 7):
    """The stance's and the flight's poses, faint to solid, with the CoM's path."""
    legs = config.leg.legs
    poses = jump_poses(result, config)
    picked = [poses[i] for i in np.linspace(0, len(poses) - 1, count).round().astype(int)]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, pose in enumerate(picked):
        _draw(ax, pose, legs, alpha=0.25 + 0.75 * k / max(count - 1, 1))
    t = result.trajectory
    ax.plot(t.com_x, t.com_z, color="0.5", lw=1, label="centre of mass, stance")
    _, duration = flight_poses(result, config, [])
    s = np.linspace(0.0, duration, 50)
    ax.plot(t.com_x[-1] + t.com_vx[-1] * s,
            t.com_z[-1] + t.com_vz[-1] * s - 0.5 * GRAVITY * s**2, "--", color="0.5",
            lw=1, label="centre of mass, flight")
    ax.axhline(0.0, color="0.3", lw=1)
    (x0, x1), (z0, z1) = _limits(picked + [np.vstack([t.com_x, t.com_z])])
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m], forward")
    ax.set_ylabel("z [m]")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(_title(result, config))
    save_figure(fig, path)


def animate_planar_jump(result, config: Config, path, fps: int = 30):
    """A GIF of the body and its legs: the stance from the plan, then the flight."""
    legs = config.leg.legs
    poses = jump_poses(result, config, fps)
    (x0, x1), (z0, z1) = _limits(poses)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.3")
    label = ax.set_title("")
    drawn = []

    def draw(i):
        for artist in drawn:
            artist.remove()
        drawn[:] = _draw(ax, poses[i], legs)
        label.set_text(f"{_title(result, config)}   {i + 1}/{len(poses)}")
        return [*drawn, label]

    movie = animation.FuncAnimation(fig, draw, frames=len(poses), blit=False)
    movie.save(path, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)


def friction_cones(result, config: Config, path):
    """Each foot's horizontal against its normal force over the stance, coloured by
    time, inside the cone |Fx| <= mu Fz."""
    t = result.trajectory
    fx, fz = np.atleast_2d(t.foot_force_x), np.atleast_2d(t.foot_force_z)
    mu = config.ground.friction
    fig, axes = plt.subplots(1, len(fx), figsize=(5.2 * len(fx), 4.2), squeeze=False)
    top = max(float(fz.max()), 1.0) * 1.1
    for leg, ax in enumerate(axes[0]):
        ax.fill_betweenx([0.0, top], [0.0, -mu * top], [0.0, mu * top], color="#e9c98f",
                         alpha=0.5, label=f"cone, μ = {mu:g}")
        points = ax.scatter(fx[leg], fz[leg], c=t.foot_force_t, cmap="viridis", s=14,
                            zorder=3)
        fig.colorbar(points, ax=ax, label="time [s]")
        ax.set_xlim(-max(mu, 0.05) * top * 1.2, max(mu, 0.05) * top * 1.2)
        ax.set_ylim(min(float(fz.min()), 0.0) - 0.02 * top, top)
        ax.set_xlabel("horizontal force Fx [N]")
        ax.set_ylabel("normal force Fz [N]")
        ax.set_title(FEET_NAMES[leg] if len(fx) > 1 else "foot")
        ax.legend(fontsize=8, loc="upper left")
    fig.suptitle(f"largest |Fx|/Fz {result.planar.friction_ratio:.3f}")
    save_figure(fig, path)


def planar_figures(result, config: Config, folder, animate: bool = True):
    """The planar design's own figures, beside the joint figures every design has."""
    jump_snapshots(result, config, folder / "jump.png")
    friction_cones(result, config, folder / "friction_cone.png")
    if animate:
        animate_planar_jump(result, config, folder / "jump.gif")


__all__ = ["animate_planar_jump", "flight_poses", "friction_cones", "jump_poses",
           "jump_snapshots", "planar_figures"]
