"""What a user holds, as the arrays the C++ analysis takes: one frame in granmd's box [0, L)^d.

`frame_of(system)` accepts
  * a (box, points) pair: box as L, (Lx, Ly), (Lx, Ly, Lz), a GSD box [Lx, Ly, Lz, xy, xz, yz],
    or a freud-like box (any object with Lx, Ly, Lz and is2D attributes, duck typed: freud is
    not a dependency); points (N, 2) or (N, 3);
  * a gsd.hoomd.Frame (gsd >= 2.8) or gsd.hoomd.Snapshot (gsd 2.x), e.g. read by gsd.hoomd.open;
  * an MDAnalysis Universe or AtomGroup, at its current frame;
  * a granmd.Simulation (its current state).
The box must be a square (2D) or a cube (3D) without tilt, as for `granmd analyze`. Positions
are put into [0, L) from the box's lower corner by the rule of granmd's file readers (the C++
wrap_into_box, the same bits as `granmd analyze` reading the same numbers): the corner is -L/2
for a freud or GSD box (centred boxes), and for a plain box or MDAnalysis 0 unless a position is
negative (then -L/2: HOOMD/freud coordinates read by another tool). Values farther than 1e6 box
lengths, NaN or inf are refused with ValueError naming the row.

Dimension: a third column that is constant is a 2D system stored in 3D (HOOMD, LAMMPS
`dimension 2`, MDAnalysis); one that varies is a 3D system. Velocities come from the frame (GSD
particles/velocity, MDAnalysis velocities, the Simulation's) or from `velocities=`, which wins;
a GSD frame whose velocities are all zero (gsd's default when the file stores none) has none.
Note that gsd fills a chunk absent from a frame with frame 0's: for HOOMD files written with
velocities in frame 0 only, pass velocities= or use `granmd analyze`, which refuses such frames.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Frame:
    """One frame in granmd's convention: box side L, wrapped position columns in [0, L), velocity
    columns (None when the system has none), dimension 2 or 3, time (tau, or the tool's unit)."""

    box_length: float
    positions: tuple
    velocities: tuple | None
    dimension: int
    time: float


def _core():
    from . import _core as core
    return core()


def _box_side(b, three, name="box"):
    """The side L of a square (2D) or cube (three=True) box given as numbers."""
    import numpy as np

    b = np.atleast_1d(np.asarray(b, dtype=float))
    if b.size == 1:
        L = float(b[0])
    elif b.size in (2, 3, 6):
        if b.size == 6 and np.any(b[3:] != 0):
            raise ValueError(f"{name} {b.tolist()}: tilted boxes are not supported (tilt factors must be 0)")
        if b[0] != b[1]:
            raise ValueError(f"{name} {b.tolist()}: the analysis needs a square box (Lx = Ly)")
        if three and (b.size == 2 or b[2] != b[0]):
            raise ValueError(f"{name} {b.tolist()}: the positions are 3D (their z varies); the 3D analysis "
                             "needs a cube box, L or (L, L, L) or [L, L, L, 0, 0, 0]")
        L = float(b[0])
    else:
        raise ValueError(f"{name}: expected L, (Lx, Ly), (Lx, Ly, Lz) or [Lx, Ly, Lz, xy, xz, yz], got {b.size} numbers")
    if not np.isfinite(L) or L <= 0:
        raise ValueError(f"{name}: the side must be finite and > 0, got {L}")
    return L


def _is_freud_box(box):
    return all(hasattr(box, a) for a in ("Lx", "Ly", "Lz", "is2D"))


def _freud_box(box, three):
    """[Lx, Ly, Lz, xy, xz, yz] of a freud-like box (tilts 0 when it has none)."""
    tilts = [float(getattr(box, t, 0.0)) for t in ("xy", "xz", "yz")]
    is2d = box.is2D() if callable(box.is2D) else bool(box.is2D)
    if is2d and three:
        raise ValueError("box: a 2D freud box (is2D) with 3D points (their z varies)")
    return [float(box.Lx), float(box.Ly), float(box.Lz), *tilts]


def columns(a, name, n=None, three=None):
    """The float64 columns of an (N, 2) or (N, 3) array: (x, y) for a 2D system, (x, y, z) for a
    3D one. three=None: decided by a varying third column; else the positions' answer."""
    import numpy as np

    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[1] not in (2, 3):
        raise ValueError(f"{name}: expected an array of shape (N, 2) or (N, 3), got {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: {a.shape[0]} rows, but positions have {n}")
    if not np.all(np.isfinite(a)):
        row = int(np.argwhere(~np.isfinite(a))[0][0])
        raise ValueError(f"{name}: not all finite (row {row} is {a[row].tolist()})")
    if three is None:
        three = a.shape[1] == 3 and a.shape[0] > 0 and np.ptp(a[:, 2]) != 0
    if three:
        if a.shape[1] != 3:
            raise ValueError(f"{name}: the positions are 3D (their z varies), so (N, 3) velocities are needed, got {a.shape}")
        return tuple(np.ascontiguousarray(a[:, d]) for d in range(3))
    if a.shape[1] == 3 and a.shape[0] and np.ptp(a[:, 2]) != 0:
        raise ValueError(f"{name}: the third column varies but the positions are 2D (their z is constant)")
    return np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1])


def _finite_time(time):
    import math

    t = float(time)
    if not math.isfinite(t):
        raise ValueError(f"time = {time}: expected a finite number")
    return t


def _unpack(system):
    """(box, points, velocities or None, origin or None, time or None or a function giving it) of
    a supported system."""
    import numpy as np

    if isinstance(system, tuple):
        if len(system) != 2:
            raise ValueError(f"system: a tuple must be (box, points), got {len(system)} items")
        box, points = system
        if _is_freud_box(box):
            return ("freud", box), points, None, "centre", None
        return box, points, None, None, None
    if hasattr(system, "configuration") and hasattr(system, "particles"):  # gsd.hoomd.Frame
        conf, part = system.configuration, system.particles
        pos = part.position
        if pos is None:
            raise ValueError("gsd frame: particles.position is not set")
        box = np.asarray(conf.box, dtype=float)
        if int(conf.dimensions) == 2:
            box = np.array([box[0], box[1], 0, *box[3:]])  # HOOMD's 2D Lz is not a side
        vel = part.velocity
        if vel is not None and not np.any(np.asarray(vel)):
            vel = None  # gsd's default: the file stores no velocities
        time = None
        log = getattr(system, "log", None) or {}
        if "granmd/time" in log:
            time = float(np.asarray(log["granmd/time"]).ravel()[0])
        return box, pos, vel, "centre", time
    if type(system).__module__.startswith("MDAnalysis") and hasattr(system, "atoms"):
        ag = system.atoms
        dims = ag.dimensions
        if dims is None:
            raise ValueError("MDAnalysis: the frame has no box (dimensions is None)")
        dims = np.asarray(dims, dtype=float)
        if np.any(dims[3:] != 90):
            raise ValueError(f"MDAnalysis: box angles {dims[3:].tolist()}: only orthogonal boxes (90, 90, 90)")
        try:
            vel = ag.velocities
        except (AttributeError, ValueError):  # MDAnalysis.exceptions.NoDataError is both
            vel = None
        # read only when no time= is given: MDAnalysis warns for readers without a dt (GSD)
        return dims[:3], ag.positions, vel, None, lambda: ag.universe.trajectory.ts.time
    if hasattr(system, "unwrapped_positions") and hasattr(system, "box_length"):  # granmd.Simulation
        return system.box_length, system.positions, system.velocities, 0.0, system.time
    raise TypeError(f"system: expected (box, points), a gsd.hoomd.Frame, an MDAnalysis Universe or "
                    f"AtomGroup, or a granmd.Simulation, got {type(system).__name__}")


def frame_of(system, *, velocities=None, time=None, origin=None):
    """The Frame of `system` (see the module docstring). velocities: (N, d) array overriding the
    system's; time: the frame's time overriding the system's (default 0); origin: the box's lower
    corner overriding the rule above."""
    box, points, own_velocities, own_origin, own_time = _unpack(system)
    pos = columns(points, "positions")
    three = len(pos) == 3
    if isinstance(box, tuple) and box[:1] == ("freud",):
        box = _freud_box(box[1], three)
    L = _box_side(box, three)
    if origin is None:
        if own_origin == "centre":
            origin = -L / 2
        elif own_origin is not None:
            origin = own_origin
        else:
            origin = -L / 2 if pos[0].size and min(c.min() for c in pos) < 0 else 0.0
    core = _core()
    wrapped = tuple(core.wrap_into_box(c, L, float(origin), f"positions[:, {d}]")[0]
                    for d, c in enumerate(pos))
    v = velocities if velocities is not None else own_velocities
    vel = None if v is None else columns(v, "velocities", pos[0].size, three)
    if time is None:
        time = own_time() if callable(own_time) else own_time
    t = _finite_time(0.0 if time is None else time)
    return Frame(L, wrapped, vel, 3 if three else 2, t)
