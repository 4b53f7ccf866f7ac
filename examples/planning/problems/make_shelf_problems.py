#!/usr/bin/env python3
"""Writes the shelf experiment's twelve planning problems (thesis ch. 4.5.2: six start/goal pairs
among Neutral, Bottom and Top, on the Easy and Hard shelves) as problem files
(include/motiongen/planning/problem_format.md), from the scenes in examples/scenes/ and the
configurations in examples/planning/shelf_configurations.json. The planner settings and costs are
centauro_shelf's defaults (its Settings), so `centauro_shelf --problem FILE` plans a problem as the
experiment does (the control cost's weight and the stop rule, which problem format 1 has no key for,
are its command-line defaults). Re-run after find_shelf_configurations --write.

usage: make_shelf_problems.py
"""
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
PLANNING = HERE.parent
SCENES = PLANNING.parent / "scenes"
PAIRS = [("neutral", "bottom"), ("neutral", "top"), ("bottom", "neutral"),
         ("bottom", "top"), ("top", "neutral"), ("top", "bottom")]


def main():
    configs = json.loads((PLANNING / "shelf_configurations.json").read_text())
    joints = configs["joints"]
    for task in ("easy", "hard"):
        scene = json.loads((SCENES / f"shelf_{task}.json").read_text())
        for start, goal in PAIRS:
            problem = {
                "format_version": scene["format_version"],
                "scene": scene["scene"],
                "robot": {
                    "problem_format_version": 1,
                    "urdf": "../../models/centauro/centauro.urdf",
                    "limits": "../../models/centauro/centauro.limits",
                    "locked": {"torso_yaw": 0.0},
                    "joints": joints,
                    "tip_frames": ["left_hand_tcp", "right_hand_tcp"],
                },
                "start": {"q": configs[task][start],
                          "note": f"{start} (thesis ch. 4.5.2), from shelf_configurations.json"},
                "goal": {"q": configs[task][goal],
                         "note": f"{goal} (thesis ch. 4.5.2), from shelf_configurations.json"},
                "planner": {
                    "keyframes": 10, "rollouts": 10, "reuse_best": 5, "max_iterations": 1000,
                    "time_limit_s": 60.0, "noise_stddev": 0.2, "noise_decay": 1.0, "h": 10.0,
                    "initial": "joint_line", "check_delta": 0.02, "validation_delta": 0.005,
                    "duration_initial_s": 0.0, "seed": 1, "threads": 1,
                    "costs": {"obstacle": "overlap_volume", "obstacle_weight": 1.0, "limits_weight": 1.0,
                              "orientation_weight": 1.0, "duration_weight": 0.5, "torque_weight": 0.5,
                              "obstacle_distance_max": 0.07, "infeasible_cost": 1000.0, "orientation": []},
                },
            }
            path = HERE / f"shelf_{task}_{start}_{goal}.json"
            path.write_text(json.dumps(problem, indent=2) + "\n")
            print("wrote", path.relative_to(PLANNING.parent.parent))


if __name__ == "__main__":
    main()
