"""Settling a 2D packing under gravity in Box2D (rigid disks, impulse-based contacts),
as the seed thesis's stability tests do (section 6.8). Shared by the client test and
``scripts/stability.py``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Simulation step (s): Box2D's usual 60 Hz.
TIME_STEP = 1.0 / 60.0
#: Velocity and position iterations of Box2D's solver per step (its recommended 8 and 3).
VELOCITY_ITERATIONS = 8
POSITION_ITERATIONS = 3
#: Segments of the polygon standing in for a circular container.
CIRCLE_SEGMENTS = 720


@dataclass
class Settled:
    """What a settle run gives back."""

    radii: np.ndarray  # radii of the Box2D circles, in their float32 precision
    before: np.ndarray  # (n, 2) centres at the start
    after: np.ndarray  # (n, 2) centres at the end
    steps: int
    asleep: bool  # every body came to rest (Box2D put it to sleep) before the end

    @property
    def displacement(self) -> np.ndarray:
        return np.linalg.norm(self.after - self.before, axis=1)


def settle(centers, radii, container, *, gravity=9.81, seconds=20.0, friction=0.5, density=1.0, restitution=0.0):
    """Drop the disks (`centers` (n, 2), `radii` (n,)) under `gravity` (along -y) in a
    static `container`: ``("box", (xmin, ymin), (xmax, ymax))`` (floor and side walls,
    open top) or ``("circle", (cx, cy), radius)`` (a closed polygon of
    :data:`CIRCLE_SEGMENTS` sides just outside the circle), for at most `seconds` of
    simulated time or until every body sleeps."""
    import Box2D  # imported here: the module is optional for the rest of the tests

    centers = np.asarray(centers, dtype=float)
    radii = np.asarray(radii, dtype=float)
    world = Box2D.b2World(gravity=(0.0, -gravity), doSleep=True)
    ground = world.CreateStaticBody()
    kind = container[0]
    if kind == "box":
        (x0, y0), (x1, y1) = container[1], container[2]
        top = y1 + (y1 - y0)
        ground.CreateEdgeChain([(x0, top), (x0, y0), (x1, y0), (x1, top)])
    elif kind == "circle":
        (cx, cy), r = container[1], container[2]
        # vertices on a slightly larger circle so that the polygon's edges (chords)
        # never cut into the true circle: R / cos(pi / segments)
        rr = r / math.cos(math.pi / CIRCLE_SEGMENTS)
        loop = [(cx + rr * math.cos(2 * math.pi * k / CIRCLE_SEGMENTS), cy + rr * math.sin(2 * math.pi * k / CIRCLE_SEGMENTS)) for k in range(CIRCLE_SEGMENTS)]
        ground.CreateFixture(shape=Box2D.b2ChainShape(vertices_loop=loop))
    else:
        raise ValueError(f"unknown container {kind!r} (box or circle)")
    bodies = []
    for (x, y), r in zip(centers, radii):
        b = world.CreateDynamicBody(position=(float(x), float(y)))
        b.CreateCircleFixture(radius=float(r), density=density, friction=friction, restitution=restitution)
        bodies.append(b)
    max_steps = int(round(seconds / TIME_STEP))
    steps = 0
    asleep = False
    while steps < max_steps:
        world.Step(TIME_STEP, VELOCITY_ITERATIONS, POSITION_ITERATIONS)
        steps += 1
        if steps % 30 == 0 and not any(b.awake for b in bodies):
            asleep = True
            break
    after = np.array([[b.position[0], b.position[1]] for b in bodies], dtype=float).reshape(-1, 2)
    got_r = np.array([b.fixtures[0].shape.radius for b in bodies], dtype=float)
    return Settled(radii=got_r, before=centers.copy(), after=after, steps=steps, asleep=asleep)
