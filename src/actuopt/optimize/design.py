"""Which entries of the parameter vector are free: the gear ratios, and the further
design variables of ``--design``."""

from __future__ import annotations

from dataclasses import dataclass, replace

from actuopt.config import Config
from actuopt.errors import ActuoptError
from actuopt.ocp.planar import task_for

# --design keys and the parameter entries they free. ``leg.leg_length`` frees the thigh
# and shank lengths with their sum (the total leg length) fixed.
DESIGN_KEYS = {
    "leg.thigh_length": ("thigh_length",),
    "leg.shank_length": ("shank_length",),
}
FIXED_TOTAL = "leg.leg_length"
# Link-length bounds. With the total fixed: shares of it (a link shorter than a tenth of
# the leg is no leg). With the total free: a factor around each configured length (the
# link masses and inertias stay as configured, so an unbounded link would grow without
# end: a longer massless stroke always jumps higher).
LENGTH_SHARE_BOUNDS = (0.1, 0.9)
LENGTH_FACTOR_BOUNDS = (0.5, 1.5)


@dataclass(frozen=True)
class DesignSpec:
    """The free variables: first the ratios, then the design variables (``names``),
    each setting the parameter entries in ``free``; ``total``: indices of the variables
    whose sum stays fixed; ``bounds``: the design variables' bounds; ``ratio_entries``:
    the entries each ratio sets (the task's :meth:`ratio_entries`)."""

    dof: int
    names: tuple[str, ...] = ()
    free_lengths: tuple[tuple[str, ...], ...] = ()
    bounds: tuple[tuple[float, float], ...] = ()
    initial: tuple[float, ...] = ()
    fixed_total: bool = False
    ratio_entries: tuple[tuple[str, ...], ...] = ()

    @property
    def empty(self) -> bool:
        return not self.names

    @property
    def free(self) -> tuple[tuple[str, ...], ...]:
        return self.ratio_entries + self.free_lengths

    @property
    def total(self) -> tuple[int, ...]:
        if not self.fixed_total:
            return ()
        return tuple(range(self.dof, self.dof + len(self.free_lengths)))

    def values(self, solution) -> dict:
        """The design variables' values in a polished solution, by their --design key."""
        found = [float(v) for v in solution.values[self.dof:]]
        if self.dof == 1 and self.names:  # one length sets both links
            return {"leg.thigh_length": found[0], "leg.shank_length": found[0]}
        return dict(zip(self.names, found))


def design_spec(config: Config, keys) -> DesignSpec:
    """The free variables of ``--design KEY,...`` (a list of keys or one comma string)."""
    return replace(_design_spec(config, keys),
                   ratio_entries=task_for(config).ratio_entries())


def _design_spec(config: Config, keys) -> DesignSpec:
    if isinstance(keys, str):
        keys = [k for k in keys.split(",") if k.strip()]
    keys = tuple(k.strip() for k in keys)
    dof, leg = config.leg.dof, config.leg
    if not keys:
        return DesignSpec(dof)
    unknown = [k for k in keys if k not in DESIGN_KEYS and k != FIXED_TOTAL]
    if unknown:
        known = ", ".join([*DESIGN_KEYS, FIXED_TOTAL])
        raise ActuoptError(f"unknown --design key {unknown[0]!r} (known: {known}; the body "
                           "mass is set with --set leg.body_mass=...)")
    fixed_total = FIXED_TOTAL in keys
    lengths = {"leg.thigh_length", "leg.shank_length"} if fixed_total else set(keys)
    total = leg.thigh_length + leg.shank_length
    lo, hi = (share * total for share in LENGTH_SHARE_BOUNDS)
    if dof == 1:
        if fixed_total:
            raise ActuoptError("a 1DoF leg has equal links: with the total length fixed "
                               "nothing is left to choose")
        # The 1DoF model needs thigh == shank: one variable sets both.
        return DesignSpec(dof, ("leg.thigh_length",), (("thigh_length", "shank_length"),),
                          (_around(leg.thigh_length),), (leg.thigh_length,))
    ordered = [k for k in DESIGN_KEYS if k in lengths]
    values = [getattr(leg, k.split(".")[1]) for k in ordered]
    bounds = [(lo, hi) if fixed_total else _around(v) for v in values]
    return DesignSpec(dof, tuple(ordered), tuple(DESIGN_KEYS[k] for k in ordered),
                      tuple(bounds),
                      tuple(getattr(leg, k.split(".")[1]) for k in ordered), fixed_total)


def _around(length: float) -> tuple[float, float]:
    return tuple(f * length for f in LENGTH_FACTOR_BOUNDS)


def config_with(config: Config, design: dict) -> Config:
    """``config`` with the design variables set (validated like any configuration)."""
    from actuopt.config import build_config

    data = config.model_dump(mode="json")
    for key, value in design.items():
        section, name = key.split(".")
        data[section][name] = value
    return build_config(data)
