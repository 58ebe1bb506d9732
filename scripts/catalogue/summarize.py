#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Merges the shards of a catalogue run and prints its figures.

Reads OUT/shard-*.jsonl (each shard's `check --json` file) and checks that
the shards split one suite alike (the same partition digest and suite size in
every header) and that together they ran every scenario exactly once. Writes
OUT/results.jsonl (all records, the latest of each scenario), OUT/junit.xml
(one testsuite per shard) and OUT/summary.json, and, with --costs, merges
OUT/costs.d/*.json (each shard's --cost-out) into the cost cache the next
run balances from. Exits 1 if a scenario failed or the shards disagree.

  summarize.py OUT [--joblog OUT/joblog.tsv] [--time OUT/time.txt] [--costs OUT/costs.json]

Standard library only.
"""
import argparse
import glob
import json
import os
import re
import sys
from xml.sax.saxutils import escape, quoteattr

COST_MARKER = '{"glassgrind":"check-cost-cache"'
RESULTS_MARKER = '{"glassgrind":"check-results"'


def read_shard(path):
    """The headers and records of one --json file (a line cut short is passed over)."""
    headers, records = [], {}
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    if not text.startswith(RESULTS_MARKER):
        sys.exit(f"summarize.py: {path} is not a results file of glassgrind check")
    for line in text.split("\n"):
        try:
            j = json.loads(line)
        except ValueError:
            continue
        if "glassgrind" in j:
            headers.append(j)
        elif "path" in j:
            records[j["path"]] = j  # the latest record of a scenario decides
    return headers, records


def read_costs(path):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        return {}
    if not text:
        return {}
    if not text.startswith(COST_MARKER):
        sys.exit(f"summarize.py: {path} is not a cost cache of glassgrind check")
    return {k: v for k, v in json.loads(text).get("seconds", {}).items() if isinstance(v, (int, float))}


def write_costs(path, seconds):
    body = ",".join(f"\n  {json.dumps(k)}: {v!r}" for k, v in sorted(seconds.items()))
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(COST_MARKER + ',"version":1,"seconds":{' + body + "\n}}\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def junit(shards):
    tests = sum(len(r) for r in shards.values())
    failures = sum(1 for r in shards.values() for j in r.values() if not j["pass"])
    total = sum(j["seconds"] for r in shards.values() for j in r.values())
    x = ['<?xml version="1.0" encoding="UTF-8"?>',
         f'<testsuites name="glassgrind catalogue" tests="{tests}" failures="{failures}" time="{total:.3f}">']
    for shard, records in sorted(shards.items()):
        fails = sum(1 for j in records.values() if not j["pass"])
        secs = sum(j["seconds"] for j in records.values())
        x.append(f'  <testsuite name="shard {shard}" tests="{len(records)}" failures="{fails}" time="{secs:.3f}">')
        for j in sorted(records.values(), key=lambda j: j["path"]):
            head = f'    <testcase classname="catalogue" name={quoteattr(j["name"])} time="{j["seconds"]:.3f}"'
            if j["status"] == "skipped":
                x.append(head + '><skipped message="passed before"/></testcase>')
            elif j["pass"]:
                x.append(head + "/>")
            else:
                x.append(head + f'><failure message={quoteattr(j["status"])}>{escape(j["message"])}</failure></testcase>')
        x.append("  </testsuite>")
    x.append("</testsuites>")
    return "\n".join(x) + "\n"


def joblog_seconds(path):
    """Each shard's wall time from GNU parallel's --joblog (by its argument, the shard index)."""
    out = {}
    with open(path) as f:
        rows = [line.rstrip("\n").split("\t") for line in f]
    for row in rows[1:]:
        if len(row) >= 9:
            m = re.search(r"(\d+)$", row[8].strip())
            if m:
                out[int(m.group(1))] = float(row[3])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="the results folder of run-parallel.sh or the Slurm array")
    ap.add_argument("--joblog", help="GNU parallel's --joblog: each shard's wall time")
    ap.add_argument("--time", help="a file holding 'wall user sys' seconds of the whole run")
    ap.add_argument("--costs", help="merge OUT/costs.d/*.json into this cost cache")
    args = ap.parse_args()

    shards, headers = {}, {}
    for path in glob.glob(os.path.join(args.out, "shard-*.jsonl")):
        m = re.search(r"shard-(\d+)\.jsonl$", path)
        if not m:
            continue
        h, records = read_shard(path)
        if not h:
            sys.exit(f"summarize.py: {path} holds no header")
        shards[int(m.group(1))], headers[int(m.group(1))] = records, h[-1]
    if not shards:
        sys.exit(f"summarize.py: no shard-*.jsonl in {args.out}")
    problems = []
    partitions = {h["partition"] for h in headers.values()}
    suites = {h["suite"] for h in headers.values()}
    counts = {int(h["shard"].split("/")[1]) for h in headers.values()}
    if len(partitions) > 1:
        problems.append(f"the shards split the suite differently ({len(partitions)} partitions): "
                        "they read different cost caches")
    if len(counts) > 1 or len(shards) != next(iter(counts)):
        problems.append(f"{len(shards)} shard files for shard counts {sorted(counts)}")
    seen = {}
    for shard, records in shards.items():
        for path in records:
            if path in seen:
                problems.append(f"{path} ran in shards {seen[path]} and {shard}")
            seen[path] = shard
    suite = next(iter(suites))
    if len(suites) > 1 or len(seen) != suite:
        problems.append(f"{len(seen)} scenarios recorded, the suite has {sorted(suites)}")

    records = [j for r in shards.values() for j in r.values()]
    failed = [j for j in records if not j["pass"]]
    skipped = sum(1 for j in records if j["status"] == "skipped")
    with open(os.path.join(args.out, "results.jsonl"), "w", encoding="utf-8") as f:
        f.write(json.dumps({"glassgrind": "check-results", "version": 1, "merged_shards": len(shards),
                            "suite": suite, "partition": sorted(partitions)[0]}, separators=(",", ":")) + "\n")
        for j in sorted(records, key=lambda j: j["path"]):
            f.write(json.dumps(j, separators=(",", ":")) + "\n")
    with open(os.path.join(args.out, "junit.xml"), "w", encoding="utf-8") as f:
        f.write(junit(shards))

    shard_scenario_s = {s: sum(j["seconds"] for j in r.values()) for s, r in shards.items()}
    summary = {"parts": len(records), "passed": len(records) - len(failed) - skipped, "failed": len(failed),
               "skipped": skipped, "shards": len(shards),
               "balanced_by": sorted({h["balanced_by"] for h in headers.values()}),
               "scenario_seconds_sum": round(sum(shard_scenario_s.values()), 3),
               "shard_scenario_seconds_max": round(max(shard_scenario_s.values()), 3),
               "shard_scenario_seconds_min": round(min(shard_scenario_s.values()), 3)}
    if min(shard_scenario_s.values()) > 0:
        summary["imbalance_scenario_seconds"] = round(max(shard_scenario_s.values()) / min(shard_scenario_s.values()), 3)
    # CPU seconds: what the partition balances, whatever else the machine runs
    shard_cpu_s = {s: sum(j.get("cpu_seconds", 0.0) for j in r.values()) for s, r in shards.items()}
    summary["shard_cpu_seconds_max"] = round(max(shard_cpu_s.values()), 3)
    summary["shard_cpu_seconds_min"] = round(min(shard_cpu_s.values()), 3)
    if min(shard_cpu_s.values()) > 0:
        summary["imbalance_shard_cpu"] = round(max(shard_cpu_s.values()) / min(shard_cpu_s.values()), 3)
    if args.joblog and os.path.exists(args.joblog):
        wall = joblog_seconds(args.joblog)
        if wall:
            summary["shard_wall_s_max"], summary["shard_wall_s_min"] = max(wall.values()), min(wall.values())
            if min(wall.values()) > 0:
                summary["imbalance_shard_wall"] = round(max(wall.values()) / min(wall.values()), 3)
    if args.time and os.path.exists(args.time):
        with open(args.time) as f:
            fields = f.read().split()
        if len(fields) >= 3:
            wall, user, system = (float(v) for v in fields[-3:])
            summary.update(wall_s=wall, cpu_s=round(user + system, 2), user_s=user, sys_s=system,
                           parts_per_s=round(len(records) / wall, 3) if wall > 0 else None)
    if args.costs:
        merged = read_costs(args.costs)
        shard_costs = sorted(glob.glob(os.path.join(args.out, "costs.d", "*.json")))
        for path in shard_costs:
            merged.update(read_costs(path))
        if shard_costs:
            write_costs(args.costs, merged)
            for path in shard_costs:
                os.remove(path)  # merged: a later run's shards start afresh
        summary["cost_cache"] = {"file": args.costs, "entries": len(merged)}
    summary["problems"] = problems
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")

    for k, v in summary.items():
        print(f"{k:>28}: {v}")
    for j in failed[:20]:
        print(f"FAILED {j['name']} ({j['file']}): {j['message']}")
    sys.exit(1 if failed or problems else 0)


if __name__ == "__main__":
    main()
