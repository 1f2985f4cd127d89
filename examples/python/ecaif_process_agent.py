#!/usr/bin/env python3
"""An agent process for ecaif that plans with ecaif.Agent: EC-AIF as a protocol agent.

Run it with the harness (docs/agent-protocol.md), e.g.

    PYTHONPATH=build/python build/bin/ecaif run scenarios/data/paper.yaml --agent ecaif \\
        --agent py=exec:"/usr/bin/python3 examples/python/ecaif_process_agent.py \\
        scenarios/data/paper.yaml" --seeds 10 --out runs/py

    usage: ecaif_process_agent.py SCENARIO_FILE [--kind ecaif|aif] [--set KEY=VALUE ...]

SCENARIO_FILE must be the file the harness runs, and `--set` must repeat the harness's own
`--set` overrides, so that the models and the agent settings here are the harness's.

It speaks ecaif-agent/1 (one JSON object per line on stdin and stdout) and acts by the paper's
Algorithm 1, as the built-in `--agent ecaif` (scenarios/model_agent.cc) does:

- for each case (the episode message's case name), `ecaif.make(file, case=...)` gives the
  builders' generative model as dense numpy arrays, and every robot gets its own controller, an
  `ecaif.Agent` on an identical copy of the EC-AIF model (`--kind aif`: on robot r's own
  agent-centric model), with the scenario's agent settings (policy_len, gamma, ...);
- at each step message, a set_target event rewrites the C of every controller; the observation
  (point labels of every hand and object, postures by name) is mapped to each model's
  observation indices; then, for each controller in robot order: infer states, infer policies,
  choose an action (pymdp's argmax of the action marginals). Its own choice is what its next
  prior uses (pymdp: `agent.action`). The first controller whose action moves its own robot
  sends it, and the loop breaks; a Stop or a move of another robot sends nothing and the loop
  goes on. A controller that did not decide keeps its beliefs.

So at most one move is sent per timestep, and on the symbolic backend this process makes the
built-in's moves (tests/bench/process_python_agent_test.cc checks every case of the paper's
file, 10 seeds). With `selection: stochastic` it draws from numpy's global RNG seeded with the
episode's seed, which are not the built-in's draws.

The cell is the harness's: the episode message's reach sets and keep-outs go to ecaif.make as
overrides (a `reach: auto` is filled from physics by the harness; ecaif.make leaves it empty).
The models are dense numpy arrays, so a case whose dense B does not fit in memory (the 50,625
states of scenarios/data/two_objects.yaml: 382 GiB) cannot be played; the process then exits
with a MemoryError naming the case. `--kind aif` takes the baseline's Algorithm 1 schedule only
(`every_robot` sends several moves per timestep, and the protocol takes one answer).

The agent settings are read from the scenario file with PyYAML (its `agent:` map, through the
`extends` chain, then the `--set agent.*` overrides), as `ecaif.make` exposes only the models.
Errors go to standard error (standard output carries answers only); the harness then fails
the episode with the process's exit status.
"""

import argparse
import copy
import json
import pathlib
import re
import sys

import numpy as np
import yaml

import ecaif

# The scenario's agent settings that ecaif.Agent takes, with the defaults of
# scenarios/scenario.h's AgentSettings.
DEFAULT_SETTINGS = {
    "policy_len": 4,
    "gamma": 16.0,
    "alpha": 16.0,
    "selection": "deterministic",
    "planner": "tree",
    "use_utility": True,
    "use_states_info_gain": True,
    "c_value": 1.0,
    "prune_mass": 0.0,
    "baseline_schedule": "algorithm1",
}

ACTION = re.compile(r"^(Move|Stop)\(([^,()]+)(?:,([^,()]+))?\)$")


def send(message):
    """Writes one message as one line and flushes it (the harness waits for the line)."""
    sys.stdout.write(json.dumps(message) + "\n")
    sys.stdout.flush()


def agent_map(path, depth=0):
    """The `agent:` map of scenario file `path`: that of the file it extends (resolved against
    its folder), patched with its own, as the loader reads them."""
    text = yaml.safe_load(pathlib.Path(path).read_text()) or {}
    settings = {}
    if "extends" in text and depth < 8:
        settings = agent_map(pathlib.Path(path).parent / text["extends"], depth + 1)
    settings.update(text.get("agent") or {})
    return settings


def agent_settings(path, overrides):
    """The agent settings of the scenario file `path` with its KEY=VALUE `overrides` (the ones
    under `agent`) applied, over the defaults."""
    settings = dict(DEFAULT_SETTINGS)
    settings.update(agent_map(path))
    for text in overrides:
        key, _, value = text.partition("=")
        value = yaml.safe_load(value)
        if key == "agent" and isinstance(value, dict):
            settings.update(value)
        elif key.startswith("agent."):
            settings[key[len("agent."):]] = value
    return settings


def cell_overrides(scenario):
    """The scenario overrides that state the episode message's reach sets and keep-outs (every
    robot's, every posture's), so that ecaif.make builds the harness's cell."""
    overrides = []
    for robot in scenario["robots"]:
        name = robot["name"]
        overrides.append(f"robots.{name}.reach={json.dumps(robot['reach'])}")
        for posture in robot["postures"]:
            overrides.append(f"robots.{name}.postures.{posture['name']}.keep_out="
                             f"{json.dumps(posture['keep_out'])}")
    return overrides


def parse_action(name):
    """(kind, robot, point) of an action name: ("Move", "UR5e", "P7") or ("Stop", "UR5e",
    None)."""
    match = ACTION.match(name)
    if not match:
        raise ValueError(f"unexpected action name {name!r}")
    return match.group(1), match.group(2), match.group(3)


class CaseModels:
    """One case's controllers before any episode: the template ecaif.Agent of every robot, what
    each model's components mean (to map observations and targets) and its controls."""

    def __init__(self, options, episode):
        scenario = episode["scenario"]
        case = episode["case"]["name"]
        self.robots = [r["name"] for r in scenario["robots"]]
        self.objects = [o["name"] for o in scenario["objects"]]
        labels = [p["label"] for p in scenario["grid"]["points"]]
        # a posture's index is its place in the robot's list of postures
        self.posture_index = {r["name"]: {p["name"]: k for k, p in enumerate(r["postures"])}
                              for r in scenario["robots"]}
        # the cell as the harness resolved it (a `reach: auto` is filled from physics by the
        # harness, not by ecaif.make): the message's reach sets and keep-outs as overrides
        env = ecaif.make(options.scenario, case=case, backend="symbolic",
                         overrides=options.overrides + cell_overrides(scenario))
        unknown = [a for a in env.action_names if a not in episode["actions"]]
        if unknown:
            raise ValueError(f"the models' actions {unknown} are not the harness's: run this "
                             f"agent on the harness's scenario file, with its --set overrides")
        changing = self.changing_postures(env, int(episode["case"]["T"]))
        env.reset(seed=0)  # back to the case's first targets, which the models' C are of
        settings = options.settings
        arguments = dict(policy_len=int(settings["policy_len"]), gamma=float(settings["gamma"]),
                         alpha=float(settings["alpha"]),
                         use_utility=bool(settings["use_utility"]),
                         use_states_info_gain=bool(settings["use_states_info_gain"]),
                         action_selection=str(settings["selection"]),
                         planner=str(settings["planner"]),
                         # the built-in agent's path: the marginals of the tree, without every
                         # policy's G and q_pi above 100,000 policies (the paper's model has
                         # 160,000 at policy_len 4); writing them out would cost ten times the
                         # decision and, on near-ties, its last bits can break a tie otherwise
                         max_policies=100_000)
        self.templates = []    # templates[r]: robot r's controller before its first decision
        self.components = []   # components[r]: (what, name, values) per modality of r's model
        self.controls = []     # controls[r][u]: (kind, robot, point) of control u of r's model
        for r, robot in enumerate(self.robots):
            if options.kind == "ecaif" and r > 0:
                # every controller holds an identical copy of the EC-AIF model: the first one's
                # (a shallow copy shares the core's read-only model; beliefs are per copy)
                self.templates.append(copy.copy(self.templates[0]))
                self.components.append(self.components[0])
                self.controls.append(self.controls[0])
                continue
            try:
                model = env.model(options.kind, r)
            except MemoryError as error:
                raise MemoryError(f"case {case}: the model's dense arrays do not fit in memory "
                                  f"({error}); ecaif.make gives dense models only") from None
            reach = next(x["reach"] for x in scenario["robots"] if x["name"] == robot)
            self.components.append(self.describe(options.kind, robot, labels, reach, changing,
                                                 [len(c) for c in model["C"]]))
            self.controls.append([parse_action(n) for n in model["control_names"]])
            self.templates.append(ecaif.Agent(A=model["A"], B=model["B"], C=model["C"],
                                              D=model["D"], **arguments))
            del model  # the Agent keeps the dense A and B; the core holds its sparse copy
        env.close()
        self._first_actions = {}

    def first_actions(self, r, agent):
        """The first control of every policy of robot r's controller, in policy order (for G;
        built at first use)."""
        if r not in self._first_actions:
            self._first_actions[r] = np.array([p[0, 0] for p in agent.policies])
        return self._first_actions[r]

    def changing_postures(self, env, horizon):
        """robot -> the sorted posture indices it takes during the case (its initial posture
        and the set_posture events'), read by walking the case's events on the symbolic world
        (Stop at every timestep): the posture components of the EC-AIF model (CasePostures)."""
        stop = env.action_names.index(f"Stop({self.robots[0]})")
        seen = {robot: set() for robot in self.robots}
        _, info = env.reset(seed=0)
        for t in range(horizon):
            for robot, posture in zip(self.robots, info["postures"]):
                seen[robot].add(int(posture))
            if t + 1 < horizon:
                info = env.step(stop)[4]
        return {robot: sorted(p) for robot, p in seen.items() if len(p) > 1}

    def describe(self, kind, robot, labels, reach, changing, sizes):
        """The components of a model, one per modality, as (what, name, values) with values[k]
        what state value k means (scenarios/model_builder.h, StateComponent): a point label,
        ("off", label) for an object displaced near it, None for "outside" (agent-centric), or
        a posture index. Checks them against the model's modality sizes."""
        if kind == "ecaif":
            components = [("hand", r, list(labels)) for r in self.robots]
            points = list(labels)
        else:
            components = [("hand", robot, list(reach))]
            points = list(reach) + [None]
        for name in self.objects:
            values = list(points)
            # with displaced-object values (agent.displaced_objects), each point has an
            # off-centre value after the centred ones
            if sizes[len(components)] != len(values):
                values += [("off", p) for p in points if p is not None]
            components.append(("object", name, values))
        if kind == "ecaif":
            components += [("posture", r, changing[r]) for r in self.robots if r in changing]
        found = [len(values) for _, _, values in components]
        if found != sizes:
            raise ValueError(f"the model's modality sizes {sizes} are not those of its "
                             f"components as read here {found}")
        return components

    @staticmethod
    def preferences(components, targets, c_value):
        """The C of a model for `targets` (object -> label or None), by the builders' rule
        (SetTargets): c_value on each object's target in its modality, 0 elsewhere; flat when
        the object has no target or the model cannot represent it."""
        C = np.empty(len(components), dtype=object)
        for m, (what, name, values) in enumerate(components):
            C[m] = np.zeros(len(values))
            target = targets.get(name) if what == "object" else None
            if target is not None and target in values:
                C[m][values.index(target)] = c_value
        return C


class Controllers:
    """The episode's controllers: one ecaif.Agent per robot, fresh from its case's templates."""

    def __init__(self, case_models, c_value):
        self.case = case_models
        self.c_value = c_value
        self.agents = [copy.copy(t) for t in case_models.templates]

    def observation(self, r, seen):
        """Robot r's model's observation of the protocol's `seen` (ToModelObservation): per
        modality the index of the observed value, None when missing or not representable; an
        agent-centric object off its reach is "outside"."""
        obs = []
        for what, name, values in self.case.components[r]:
            if what == "hand":
                value = seen["hands"].get(name)
            elif what == "object":
                value = seen["objects"].get(name)
                # a displaced object, where the model has the values for it
                if value is not None and seen.get("off_centre", {}).get(name) and \
                        ("off", value) in values:
                    value = ("off", value)
            else:
                value = self.case.posture_index[name].get(seen["postures"].get(name))
            if value is not None and value in values:
                obs.append(values.index(value))
            elif value is not None and what == "object" and None in values:
                obs.append(values.index(None))  # a point the model does not have: "outside"
            else:
                obs.append(None)  # missing, or a value the model cannot represent
        return obs

    def step(self, message):
        """The answer to one step message, by Algorithm 1."""
        if any(e.get("type") == "set_target" for e in message.get("events", [])):
            # a new target rewrites every controller's C (also those that will not decide)
            for r, agent in enumerate(self.agents):
                agent.C = CaseModels.preferences(self.case.components[r], message["targets"],
                                                 self.c_value)
        seen = message["observation"]
        for r, agent in enumerate(self.agents):
            agent.infer_states(self.observation(r, seen))
            agent.infer_policies()
            u = int(agent.sample_action()[0])  # its own choice forms its next prior
            kind, robot, point = self.case.controls[r][u]
            if kind == "Move" and robot == self.case.robots[r]:
                answer = {"action": f"Move({robot},{point})",
                          "probability": float(agent.action_marginals[0][u])}
                if agent.G is not None:
                    # the best G of a policy that starts with the chosen action
                    firsts = self.case.first_actions(r, agent)
                    answer["G"] = float(np.max(agent.G[firsts == u]))
                return answer
        # no controller moved itself: the timestep passes without motion
        return {"action": f"Stop({self.case.robots[0]})"}


def parse_arguments(argv):
    """The command line: the scenario file, the model kind and the scenario overrides."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scenario", help="the scenario file the harness runs")
    parser.add_argument("--kind", choices=("ecaif", "aif"), default="ecaif",
                        help="the models: EC-AIF (default) or the agent-centric baseline")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE", help="a scenario override, as the harness's --set")
    options = parser.parse_args(argv)
    options.settings = agent_settings(options.scenario, options.overrides)
    if float(options.settings["prune_mass"]) > 0:
        parser.error("agent.prune_mass > 0: ecaif.Agent plans exactly only")
    if options.kind == "aif" and options.settings["baseline_schedule"] != "algorithm1":
        parser.error("agent.baseline_schedule every_robot sends several moves per timestep; "
                     "the protocol takes one answer")
    return options


def main():
    """Answers the harness's messages until the end of input."""
    options = parse_arguments(sys.argv[1:])
    c_value = float(options.settings["c_value"])
    cases = {}  # case and cell -> CaseModels, built at its first episode, then reused
    controllers = None
    for line in sys.stdin:
        message = json.loads(line)
        kind = message.get("type")
        if kind == "episode":
            # a case's models, for the cell the message describes
            key = json.dumps([message["scenario"], message["case"]], sort_keys=True)
            if key not in cases:
                cases[key] = CaseModels(options, message)
            np.random.seed(int(message["seed"]) % 2**32)  # stochastic selection's draws
            controllers = Controllers(cases[key], c_value)
            send({"type": "ready"})
        elif kind == "step":
            send(controllers.step(message))
        # "end": the episode's result; nothing to answer


if __name__ == "__main__":
    main()
