"""Run an evaluate_fleet sweep on a Dask cluster: the instances are cut into contiguous ranges,
each range is a Dask task that runs the evaluate_fleet executable (`--instance-range A..B`) on
some worker, and the shards' instances.csv are merged (`evaluate_fleet --merge`) into the
instances.csv, summary.csv and summary.md a single run writes. An instance's seeds depend only on
the seed and its id, so with `--rollouts R` (fixed rollouts) instances.csv and summary.csv are the
same bytes as a single run's; summary.md differs only in its time line. With `--budget-factor`
(anytime planning) the tree searches depend on the time they get, on a cluster as on one machine.

Usage:
    dask_evaluate_fleet.py --map MAP.yaml --graph GRAPH.yaml --out-dir DIR
                           (--scheduler tcp://HOST:PORT | --local-workers N)
                           [--tasks N] [--num-instances 1000] [--retries 1]
                           [--evaluate-fleet PATH] [--keep-shards] [--quiet]
                           [-- more evaluate_fleet flags, e.g. --rollouts 1000 --robot-speeds 0.1,0.5]

Cluster (as scripts/dask_solve_policies.py):
    --scheduler tcp://HOST:PORT   use a running cluster (dask-scheduler + dask-worker processes)
    --local-workers N             start a LocalCluster of N worker processes (one thread each)
                                  listening on 127.0.0.1 only, without a dashboard

MAP, GRAPH and the executable must be the same paths on every worker (a shared file system);
each task runs in this program's working directory, so relative paths mean what they mean here.
A task writes into a temporary folder on its worker and sends its instances.csv back; the shards
are kept in DIR/shards/ with --keep-shards. Tasks: --tasks N ranges (default: twice the
cluster's worker threads, at most one per instance); a failing task is retried --retries times,
then the run stops with the task's error and nothing is written.

Exit status: 0 done, 1 a task or the merge failed, 2 bad command line.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

from multi_robot_guidance.dask_solve_policies import (RunnerError, add_cluster_arguments, check_cluster_arguments,
                                                      close_cluster, find_executable, open_cluster,
                                                      reports_as_completed, require_map_and_graph,
                                                      split_passthrough)
from multi_robot_guidance.files import write_atomically

# Flags the runner sets itself for every task.
OWN_FLAGS = ("--map", "--graph", "--out-dir", "--num-instances", "--instance-range", "--merge")


def instance_ranges(num_instances, count):
    """`count` contiguous ranges (first, last), inclusive, covering 0 .. num_instances - 1, their
    sizes differing by at most one."""
    count = max(1, min(count, num_instances))
    ranges, first = [], 0
    for i in range(count):
        size = num_instances // count + (1 if i < num_instances % count else 0)
        ranges.append((first, first + size - 1))
        first += size
    return ranges


def run_range(task):
    """One Dask task: evaluate_fleet on instances task['first']..task['last']. Runs on a worker;
    returns a small report with the shard's instances.csv."""
    import os
    import shutil
    import socket
    import subprocess
    import tempfile
    import time

    start = time.time()
    host = socket.gethostname()
    shard = f"{task['first']}..{task['last']}"
    if not os.path.isdir(task["cwd"]):
        raise RuntimeError(f"instances {shard} on {host}: working directory {task['cwd']} does not exist there "
                           "(use absolute paths on a shared file system)")
    scratch = tempfile.mkdtemp(prefix="dask_evaluate_fleet.")
    try:
        out = os.path.join(scratch, "out")
        cmd = [task["exe"]] + task["args"] + ["--instance-range", shard, "--out-dir", out]
        proc = subprocess.run(cmd, cwd=task["cwd"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"instances {shard} on {host}: evaluate_fleet exit {proc.returncode}: "
                               f"{proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else proc.stdout.strip()}")
        with open(os.path.join(out, "instances.csv"), "rb") as handle:
            table = handle.read()
        return {"index": task["index"], "shard": shard, "host": host, "seconds": time.time() - start,
                "table": table}
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def parse_args(argv):
    argv, passthrough = split_passthrough(argv)
    parser = argparse.ArgumentParser(
        prog="dask_evaluate_fleet.py",
        description="Run evaluate_fleet's instances in shards spread over a Dask cluster and merge them.")
    parser.add_argument("--map", required=True)
    parser.add_argument("--graph", required=True)
    parser.add_argument("--out-dir", required=True)
    add_cluster_arguments(parser)
    parser.add_argument("--num-instances", type=int, default=1000)
    parser.add_argument("--evaluate-fleet", default="")
    parser.add_argument("--keep-shards", action="store_true")
    args = parser.parse_args(argv)
    check_cluster_arguments(parser, args)
    if args.num_instances < 1:
        parser.error("--num-instances: must be at least 1")
    for flag in passthrough:
        if flag.split("=", 1)[0] in OWN_FLAGS:
            parser.error(f"{flag.split('=', 1)[0]} after '--': the runner sets it (give --map, --graph, "
                         "--out-dir and --num-instances before '--')")
    args.passthrough = passthrough
    return args


def run(args):
    log = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    exe = find_executable("evaluate_fleet", args.evaluate_fleet)
    require_map_and_graph(args)
    common = ["--map", args.map, "--graph", args.graph, "--num-instances", str(args.num_instances)] + args.passthrough
    t0 = time.time()
    client, cluster = open_cluster(args, sys.modules[__name__])
    tables = {}
    try:
        threads = sum(client.nthreads().values())
        ranges = instance_ranges(args.num_instances, args.tasks or 2 * threads)
        log(f"dask_evaluate_fleet: {args.num_instances} instances in {len(ranges)} shards on "
            f"{len(client.nthreads())} workers ({threads} threads) at {client.scheduler.address}")
        tasks = [{"exe": exe, "cwd": os.getcwd(), "args": common, "index": i, "first": first, "last": last}
                 for i, (first, last) in enumerate(ranges)]
        futures = [client.submit(run_range, t, key=f"evaluate-fleet-{t['first']}-{t['last']}", pure=False,
                                 retries=args.retries) for t in tasks]
        for done, report in enumerate(reports_as_completed(futures), 1):
            tables[report["index"]] = report["table"]
            log(f"  instances {report['shard']} on {report['host']}: {report['seconds']:.1f} s ({done}/{len(ranges)})")
    finally:
        close_cluster(client, cluster)

    # The shards' tables beside the output (so that the merge never reads a stale one), merged.
    os.makedirs(args.out_dir, exist_ok=True)
    shards = tempfile.mkdtemp(prefix=".shards.", dir=args.out_dir)
    try:
        dirs = []
        for i in sorted(tables):
            d = os.path.join(shards, f"shard-{i}")
            os.makedirs(d)
            write_atomically(os.path.join(d, "instances.csv"), tables[i])
            dirs.append(d)
        merge = subprocess.run([exe] + common + ["--merge", ",".join(dirs), "--out-dir", args.out_dir],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if merge.returncode != 0:
            raise RunnerError(f"merge failed: {merge.stderr.strip() or merge.stdout.strip()}")
        if args.keep_shards:
            kept = os.path.join(args.out_dir, "shards")
            shutil.rmtree(kept, ignore_errors=True)
            os.rename(shards, kept)
    finally:
        shutil.rmtree(shards, ignore_errors=True)
    log(f"dask_evaluate_fleet: {os.path.join(args.out_dir, 'instances.csv')}, summary.csv, summary.md in "
        f"{time.time() - t0:.1f} s")
    return 0


def main(argv):
    args = parse_args(argv[1:])
    try:
        return run(args)
    except RunnerError as err:
        print(f"dask_evaluate_fleet: {err}", file=sys.stderr)
        return 1
