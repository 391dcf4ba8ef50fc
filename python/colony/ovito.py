"""Rods as rods in OVITO.

colony's GSD stores each rod as a HOOMD particle: position, orientation (the rod's axis is the body x axis) and
diameter d0, with the rod's total tip-to-tip length in `log/particles/length`, which the HOOMD shape schema has no
place for. OVITO therefore draws every rod as a sphere of diameter d0. `rods_modifier` turns them into
spherocylinders of their own length:

- shape Spherocylinder, `Aspherical Shape` = (d0/2, d0/2, l − d0): OVITO's spherocylinder has radius X and a
  cylindrical part of length Z between its caps, so the tip-to-tip length is Z + d0 = l (l ≤ d0, a disk, gives Z = 0);
- `Orientation` composed with a quarter turn about y, which takes OVITO's cylinder axis (body z) to the rod's
  axis (body x);
- `Color` by orientation (the nematic angle θ mod π as a hue, so θ and θ + π match), strain (`Particle Type`) or
  generation.

In OVITO's Python:   pipeline.modifiers.append(colony.ovito.rods_modifier)
                     (or functools.partial(colony.ovito.rods_modifier, color="generation"))
In OVITO's GUI: add a "Python script" modifier and load this file; it defines `modify(frame, data)`.
"""

import colorsys

import numpy as np

COLORS = ("orientation", "strain", "generation", "none")


def _qmul(a, b):
    """Hamilton products of quaternions stored as (x, y, z, w) rows, OVITO's order."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.column_stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def rod_angles(orientation):
    """θ of each rod from OVITO's (x, y, z, w) orientation of colony's (cos θ/2, 0, 0, sin θ/2)."""
    q = np.asarray(orientation, dtype=float)
    return 2.0 * np.arctan2(q[:, 2], q[:, 3])


def orientation_colors(theta):
    """RGB rows: the hue is 2θ, so a rod and the same rod turned by π get one colour."""
    hue = np.mod(theta, np.pi) / np.pi
    return np.array([colorsys.hsv_to_rgb(h, 0.85, 0.95) for h in hue]).reshape(-1, 3)


def _ramp(values):
    """A blue → yellow ramp over the range of `values`."""
    v = np.asarray(values, dtype=float)
    span = np.ptp(v) if v.size else 0.0
    t = (v - v.min()) / span if span > 0 else np.zeros_like(v)
    lo, hi = np.array([0.23, 0.30, 0.75]), np.array([0.99, 0.85, 0.15])
    return lo + t[:, None] * (hi - lo)


def rods_modifier(frame, data, color="orientation"):
    """Draw colony's rods as spherocylinders of their own length (see the module's documentation)."""
    if color not in COLORS:
        raise ValueError(f"color: expected one of {', '.join(COLORS)}, got {color!r}")
    names = set(data.particles.keys())
    missing = [k for k in ("length", "Radius", "Orientation") if k not in names]
    if missing:
        raise ValueError(f"not a colony trajectory: no particle propert{'y' if len(missing) == 1 else 'ies'} "
                         f"{', '.join(missing)} (colony writes log/particles/length, diameter and orientation)")
    from ovito.vis import ParticlesVis

    radius = np.asarray(data.particles["Radius"], dtype=float)
    length = np.asarray(data.particles["length"], dtype=float)
    q = np.asarray(data.particles["Orientation"], dtype=float)
    n = len(radius)
    shape = np.column_stack([radius, radius, np.maximum(length - 2.0 * radius, 0.0)])
    data.particles_.create_property("Aspherical Shape", data=shape)
    half = np.sqrt(0.5)
    data.particles_.create_property("Orientation", data=_qmul(q, np.tile([0.0, half, 0.0, half], (n, 1))))
    data.particles_.vis.shape = ParticlesVis.Shape.Spherocylinder
    if color == "orientation":
        data.particles_.create_property("Color", data=orientation_colors(rod_angles(q)))
    elif color == "strain":
        types = np.asarray(data.particles["Particle Type"])
        palette = np.array([[0.12, 0.47, 0.71], [1.0, 0.5, 0.05], [0.17, 0.63, 0.17], [0.84, 0.15, 0.16],
                            [0.58, 0.40, 0.74], [0.55, 0.34, 0.29], [0.89, 0.47, 0.76], [0.5, 0.5, 0.5]])
        data.particles_.create_property("Color", data=palette[types % len(palette)])
    elif color == "generation":
        data.particles_.create_property("Color", data=_ramp(data.particles["generation"]))


def modify(frame, data):
    """The entry point of OVITO's "Python script" modifier (GUI): colour by orientation."""
    rods_modifier(frame, data)
