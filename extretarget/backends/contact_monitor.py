"""Robot-environment and object-obstacle contact, measured once per control tick.

The paper's primitives assume no robot-environment contact (Sec. III). A real Franka's collision
reflex stops the arm when a link presses on something hard, so any robot link pushing on the ground,
the wall or an obstacle above `limit` N (20 N) ends the trial as a collision (`RobotCollision`);
below that, the peak force and the time in contact are recorded per (link, body) pair. The object
striking an obstacle is recorded the same way (not a failure: the task goal judges its result).

One `getContactPoints()` call per control tick returns the robot's contacts of the last physics
step (one more the object's, if the scene has obstacles); their few points are summed per pair in
Python (no Python per physics step).
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as pb

#: N: a robot link pressing on the environment harder than this is a collision (Franka's reflex).
COLLISION_FORCE = 20.0


class RobotCollision(RuntimeError):
    """A robot link pressed on the environment above the collision force."""

    def __init__(self, link: str, body: str, force: float, t: float):
        super().__init__(f"{link} pressed on {body} at {force:.1f} N (> {COLLISION_FORCE:g} N) at t = {t:.2f} s")
        self.link, self.body, self.force, self.t = link, body, force, t


@dataclass
class PairStat:
    a: str               # robot link, or the object
    b: str               # environment body
    peak_force: float = 0.0   # N, the largest summed normal force of one tick
    time: float = 0.0         # s in contact (ticks with a positive force x control period)

    def as_dict(self) -> dict:
        return {"a": self.a, "b": self.b, "peak_force": round(self.peak_force, 3), "time": round(self.time, 4)}


class ContactMonitor:
    def __init__(self, client: int, robot: int, obj: int, env: dict[int, str], obstacles: set[int],
                 dt: float, limit: float | None = COLLISION_FORCE, force_scale: float = 1.0):
        """env: environment body id -> name (ground, wall, obstacles); obstacles: the ids of the
        obstacles among them (object contacts with these are recorded); limit None: record only;
        force_scale: getContactPoints' normal force to N (`World.force_scale`)."""
        self.client, self.robot, self.object, self.force_scale = client, robot, obj, force_scale
        self.env, self.obstacles, self.dt, self.limit = env, obstacles, dt, limit
        self.links = {-1: pb.getBodyInfo(robot, physicsClientId=client)[0].decode()}
        for j in range(pb.getNumJoints(robot, physicsClientId=client)):
            self.links[j] = pb.getJointInfo(robot, j, physicsClientId=client)[12].decode()
        self.reset()

    def reset(self) -> None:
        self.robot_env: dict[tuple[int, int], PairStat] = {}
        self.object_obstacle: dict[int, PairStat] = {}

    def tick(self, t: float) -> None:
        c, scale = self.client, self.force_scale
        # The robot's own contacts (PyBullet puts the queried body first: A = robot, cp[3] its link)
        # and, with obstacles about, the object's: the same points as in the full contact list, in
        # its order, without the object-ground and object-wall points nothing here reads.
        robot: dict[tuple[int, int], float] = {}
        env = self.env
        for cp in pb.getContactPoints(self.robot, physicsClientId=c):
            if cp[2] in env and cp[9] > 0.0:        # most points are the fingers on the object
                k = (cp[3], cp[2])
                robot[k] = robot.get(k, 0.0) + cp[9] * scale
        if self.obstacles:
            obj: dict[int, float] = {}
            for cp in pb.getContactPoints(self.object, physicsClientId=c):
                f = cp[9] * scale
                if f > 0.0 and cp[2] in self.obstacles:
                    obj[cp[2]] = obj.get(cp[2], 0.0) + f
            for body, f in obj.items():
                self._add(self.object_obstacle, body, "object", body, f)
        for (link, body), f in robot.items():
            s = self._add(self.robot_env, (link, body), self.links[link], body, f)
            if self.limit is not None and f > self.limit:
                raise RobotCollision(s.a, s.b, f, t)

    def _add(self, stats: dict, key, a: str, body: int, f: float) -> PairStat:
        """One tick's summed force f of a pair into its record."""
        s = stats.get(key)
        if s is None:
            s = stats[key] = PairStat(a, self.env[body])
        s.peak_force = max(s.peak_force, f)
        s.time += self.dt
        return s

    def summary(self) -> dict:
        return {"robot_env": [s.as_dict() for s in self.robot_env.values()],
                "object_obstacle": [s.as_dict() for s in self.object_obstacle.values()]}
