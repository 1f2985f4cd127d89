#!/usr/bin/env python3
"""An agent process for ecaif: it plays the shortest plan it computes from what it is told.

Run it with the harness, e.g.

    ecaif run scenarios/data/paper.yaml --agent mine=exec:"python3 examples/agents/optimal_agent.py"

It speaks the protocol ecaif-agent/1 (docs/agent-protocol.md): one JSON object per line on
stdin and stdout. It uses the standard library only.

What it does: from the episode message it learns the grid, each robot's home, reach and
postures (with the keep-outs they cast), and the objects. Each timestep it reads the
observation (every hand's and object's point, every robot's posture) and the current targets,
searches breadth-first over the rules of the discrete world for a shortest sequence of moves
that makes the case succeed, and answers with its first move. This is what the built-in
`--agent optimal` does from the true state; on the symbolic backend, without observation faults,
both make the same moves.
"""

import json
import sys
from collections import deque


def send(message):
    """Writes one message as one line and flushes it (the harness waits for the line)."""
    sys.stdout.write(json.dumps(message) + "\n")
    sys.stdout.flush()


class Cell:
    """The facts of the scenario that the rules need, from the episode message."""

    def __init__(self, episode):
        scenario = episode["scenario"]
        self.robots = [r["name"] for r in scenario["robots"]]
        self.objects = [o["name"] for o in scenario["objects"]]
        self.home = {r["name"]: r["home"] for r in scenario["robots"]}
        # reach in the order the harness lists it (grid order): the search tries moves in robot
        # order, then in this order, so among shortest plans it finds the same first one
        self.reach = {r["name"]: r["reach"] for r in scenario["robots"]}
        # keep_out[robot][posture][other robot]: the points that posture keeps the other out of
        self.keep_out = {
            r["name"]: {p["name"]: p["keep_out"] for p in r["postures"]}
            for r in scenario["robots"]
        }
        self.first_robot = self.robots[0]


# A state is (hands, objects): hands a tuple of point labels per robot, objects a tuple of
# (point label, off_centre) per object. Postures only change by events, so a search keeps them
# fixed (a dict robot -> posture name).


def holds(cell, hands, objects, r):
    """A robot holds an object when its hand is at the object's point (at home too)."""
    hand = hands[r]
    return any(point == hand for point, _ in objects)


def succeeds(cell, hands, objects, targets):
    """Every object with a target lies centred at it, and no hand away from home holds it."""
    if not targets:
        return False
    for o, name in enumerate(cell.objects):
        if name not in targets:
            continue
        point, off_centre = objects[o]
        if point != targets[name] or off_centre:
            return False
        for r, robot in enumerate(cell.robots):
            if hands[r] == point and hands[r] != cell.home[robot]:
                return False
    return True


def apply_move(cell, hands, objects, postures, r, w):
    """The state after Move(robot r, point w) by the five rules, in order."""
    robot = cell.robots[r]
    # rule 1: outside the robot's reach, nothing changes
    if w not in cell.reach[robot]:
        return hands, objects
    # rule 2: another hand at w, or w in the keep-out another robot's posture casts on this one
    for q, other in enumerate(cell.robots):
        if q == r:
            continue
        if hands[q] == w:
            return hands, objects
        if w in cell.keep_out[other][postures[other]].get(robot, []):
            return hands, objects
    # rule 3: carry the held object to w (a point takes one object), then rest at home
    if holds(cell, hands, objects, r):
        hand = hands[r]
        if any(point == w and point != hand for point, _ in objects):
            return hands, objects
        objects = tuple((w, False) if point == hand else (point, off) for point, off in objects)
        hands = hands[:r] + (cell.home[robot],) + hands[r + 1:]
        return hands, objects
    # rule 4: an object lies at w: the hand goes there and grasps it (centred)
    for o, (point, _) in enumerate(objects):
        if point == w:
            hands = hands[:r] + (w,) + hands[r + 1:]
            objects = objects[:o] + ((w, False),) + objects[o + 1:]
            return hands, objects
    # rule 5: nothing to grasp, nothing lasting changes
    return hands, objects


def shortest_plan(cell, hands, objects, postures, targets):
    """A shortest list of (robot index, point) moves to success; [] when done; None when none."""
    if succeeds(cell, hands, objects, targets):
        return []
    moves = [(r, w) for r, robot in enumerate(cell.robots) for w in cell.reach[robot]]
    start = (hands, objects)
    parent = {start: None}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        for r, w in moves:
            nxt = apply_move(cell, state[0], state[1], postures, r, w)
            if nxt == state or nxt in parent:
                continue
            parent[nxt] = (state, (r, w))
            if succeeds(cell, nxt[0], nxt[1], targets):
                plan = []
                while parent[nxt] is not None:
                    nxt, move = parent[nxt]
                    plan.append(move)
                return plan[::-1]
            queue.append(nxt)
    return None


def decide(cell, step):
    """The answer to one step message."""
    seen = step["observation"]
    hands = tuple(seen["hands"][robot] for robot in cell.robots)
    objects = tuple((seen["objects"][name], seen["off_centre"][name]) for name in cell.objects)
    stop = {"action": "Stop(%s)" % cell.first_robot}
    if None in hands or any(point is None for point, _ in objects):
        return stop  # something is off the grid: no state of the rules stands for it
    plan = shortest_plan(cell, hands, objects, seen["postures"], step["targets"])
    if not plan:
        return stop  # done, or no plan from here
    r, w = plan[0]
    return {"action": "Move(%s,%s)" % (cell.robots[r], w), "probability": 1.0}


def main():
    cell = None
    for line in sys.stdin:
        message = json.loads(line)
        kind = message["type"]
        if kind == "episode":
            cell = Cell(message)
            send({"type": "ready"})
        elif kind == "step":
            send(decide(cell, message))
        elif kind == "end":
            pass  # the episode's result: success, timesteps, cause; nothing to answer


if __name__ == "__main__":
    main()
