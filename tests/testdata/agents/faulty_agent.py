#!/usr/bin/env python3
"""A test agent for the process-agent tests: it misbehaves in every episode of an even seed.

    faulty_agent.py MODE

MODE says how, at the step message of timestep 1 of an episode with an even seed:
  crash    the process kills itself with SIGSEGV
  exit     the process exits with status 3
  hang     the process stops answering (sleeps)
  garbage  it answers a line that is not JSON
  illegal  it answers an action the scenario does not have
  quiet    it closes its stdout (and keeps reading)
  slow     nothing goes wrong, but every answer takes 20 ms (a batch to kill part way)
In every other step, and in episodes of odd seeds, it answers no action ({"action": null}).
"""

import json
import os
import signal
import sys
import time

mode = sys.argv[1]
seed = None
for line in sys.stdin:
    message = json.loads(line)
    if message["type"] == "episode":
        seed = message["seed"]
        print(json.dumps({"type": "ready"}), flush=True)
    elif message["type"] == "step":
        if mode == "slow":
            time.sleep(0.02)
        if seed % 2 == 0 and message["t"] == 1:
            if mode == "crash":
                os.kill(os.getpid(), signal.SIGSEGV)
            elif mode == "exit":
                sys.exit(3)
            elif mode == "hang":
                time.sleep(3600)
            elif mode == "garbage":
                print("hello, harness", flush=True)
                continue
            elif mode == "illegal":
                print(json.dumps({"action": "Fly(UR5e,P7)"}), flush=True)
                continue
            elif mode == "quiet":
                os.close(sys.stdout.fileno())
                continue
        print(json.dumps({"action": None}), flush=True)
