"""`resbed sweep` over a full-length chapter-3 scenario on Cyclone DDS: tables,
statistics, the report, resuming, GNU parallel, a failed run."""
import math
import os
import signal
import sys
import subprocess
import time

from mp_support import BIN, case, check_committed, fail, out_dir, read_runs_csv, resbed, summary

CH3 = ["scenarios/ch3_fdi.yaml", "scenarios/ch3_hinf_baseline.yaml"]


def timing_free(rows):
    """runs.csv rows without the columns that measure wall time (everything else is deterministic)."""
    return [{k: v for k, v in r.items() if "wall" not in k and k != "real_time_factor"} for r in rows]


@case(timeout=1500, cost=35)
def sweep():
    """resbed sweep: a 4-run sweep of the full-length chapter-3 method on cyclone with --jobs 2,
    each run in its own domain and network namespace; the thesis seed gives the committed (inproc)
    digests; runs.csv/aggregate.csv agree with the runs' summaries; a second call skips every run;
    the --dry-run command lines run by GNU parallel give the same tables as --jobs 2; a failed run
    is a row; an interrupted sweep resumes."""
    import csv
    # 1. Full length on a DDS transport, two at a time.
    path = out_dir("sweep-ch3")
    args = ["sweep", CH3[0], "--seeds", "36,1-3", "--transport", "cyclone", "--jobs", "2", "--out", path]
    proc, wall = resbed(*args, timeout=900)
    if proc.returncode != 0:
        fail(f"sweep exited {proc.returncode}: {proc.stderr}")
    print(f"4-run full-length ch3 sweep on cyclone, --jobs 2: {wall:.1f} s")
    if "4/4 runs" not in proc.stderr or "ETA" not in proc.stderr:
        fail(f"no progress with runs done and ETA: {proc.stderr}")
    rows = read_runs_csv(path)
    if [r["seed"] for r in rows] != ["36", "1", "2", "3"] or any(r["status"] != "ok" for r in rows):
        fail(f"runs.csv: {[(r['seed'], r['status'], r['failure']) for r in rows]}")
    domains = [int(r["domain"]) for r in rows]
    if len(set(domains)) != 4:
        fail(f"runs shared DDS domains: {domains}")
    summaries = [summary(os.path.join(path, r["dir"])) for r in rows]
    for r, s in zip(rows, summaries):
        if s["domain_id"] != int(r["domain"]) or s["transport"] != "cyclone" or s["seed"] != int(r["seed"]):
            fail(f"{r['run']}: summary says domain {s['domain_id']}, transport {s['transport']}, seed {s['seed']}")
        if r["trace_digest"] != s["trace_digest"] or float(r["metrics.mse_tail"]) != s["metrics"]["mse_tail"]:
            fail(f"{r['run']}: runs.csv does not hold the run's summary")
    check_committed("ch3_fdi", summaries[0])  # full length, cyclone == the committed inproc digests
    if len({s["true_state_digest"] for s in summaries}) != 4:
        fail("different seeds gave the same plant noise")
    with open(os.path.join(path, "aggregate.csv"), newline="") as f:
        agg = {r["metric"]: r for r in csv.DictReader(f)}
    tails = [s["metrics"]["mse_tail"] for s in summaries]
    mean = sum(tails) / 4
    std = math.sqrt(sum((t - mean) ** 2 for t in tails) / 3)
    half = 3.182446305284263 * std / 2  # t_{0.975,3} * std / sqrt(4)
    a = agg["metrics.mse_tail"]
    for key, want in [("n", 4), ("mean", mean), ("std", std), ("min", min(tails)), ("max", max(tails)),
                      ("median", sorted(tails)[1] / 2 + sorted(tails)[2] / 2), ("ci95_low", mean - half),
                      ("ci95_high", mean + half)]:
        if abs(float(a[key]) - want) > 1e-9 * (1 + abs(want)):
            fail(f"aggregate.csv mse_tail {key} = {a[key]}, computed from the summaries {want}")
    if float(agg["success"]["mean"]) != 1.0:
        fail(f"success rate {agg['success']['mean']}")
    # resbed report SWEEP_DIR: the distributions per cell, the aggregate table, the median run's report.
    proc, _ = resbed("report", path)
    rep = os.path.join(path, "report")
    figures = ["dist_metrics.mse_tail.png", "dist_metrics.mse_windows.pre_attack.png", "dist_sweep_wall_s.png"]
    if proc.returncode != 0 or not all(os.path.getsize(os.path.join(rep, f)) > 1000 for f in figures):
        fail(f"resbed report of the sweep: {proc.returncode} {proc.stderr}; {os.listdir(rep) if os.path.isdir(rep) else None}")
    with open(os.path.join(rep, "report.md")) as f:
        text = f.read()
    median_seed = sorted(zip(tails, [r["seed"] for r in rows]))[1][1]  # the lower middle of 4
    if "| ch3_fdi | metrics.mse_tail | 4 |" not in text:
        fail("report.md lacks the aggregate row of mse_tail")
    if f"ch3_fdi: seed {median_seed}" not in text or not os.path.exists(os.path.join(rep, "runs", "report.md")):
        fail(f"report.md does not give the median run (seed {median_seed}): {text[-400:]}")
    # 2. A second call skips every completed run.
    stamps = [os.path.getmtime(os.path.join(path, r["dir"], "summary.json")) for r in rows]
    proc, _ = resbed(*args, timeout=120)
    if proc.returncode != 0 or "4 ok (4 complete before this call)" not in proc.stderr:
        fail(f"second call did not skip the completed runs: {proc.returncode} {proc.stderr}")
    if stamps != [os.path.getmtime(os.path.join(path, r["dir"], "summary.json")) for r in rows]:
        fail("the second call ran a completed run again")

    # 3. --dry-run through GNU parallel == --jobs 2 (a shortened sweep).
    short = ["--set", "duration=30", "--set", "attacks[0].from=22", "--set", "attacks[1].from=26"]
    grid = ["sweep", CH3[0], CH3[1], "--seeds", "4-5", "--transport", "cyclone", *short]
    by_jobs, by_parallel = out_dir("sweep-jobs"), out_dir("sweep-parallel")
    proc, _ = resbed(*grid, "--jobs", "2", "--out", by_jobs)
    if proc.returncode != 0:
        fail(f"--jobs 2 sweep exited {proc.returncode}: {proc.stderr}")
    proc, _ = resbed(*grid, "--out", by_parallel, "--dry-run")
    commands = proc.stdout.splitlines()
    if proc.returncode != 0 or len(commands) != 4 or not all("--domain" in c and " run " in c for c in commands):
        fail(f"--dry-run printed {commands}: {proc.stderr}")
    par = subprocess.run(["parallel", "--will-cite", "-j", "2"], input=proc.stdout, capture_output=True, text=True,
                         timeout=600)
    if par.returncode != 0:
        fail(f"GNU parallel exited {par.returncode}: {par.stderr}")
    proc, _ = resbed(*grid, "--out", by_parallel, "--collect")
    if proc.returncode != 0 or "4 ok (4 complete before this call)" not in proc.stderr:
        fail(f"--collect after GNU parallel: {proc.returncode} {proc.stderr}")
    if timing_free(read_runs_csv(by_jobs)) != timing_free(read_runs_csv(by_parallel)):
        fail("the runs of GNU parallel differ from those of --jobs 2")
    with open(os.path.join(by_jobs, "aggregate.csv")) as f1, open(os.path.join(by_parallel, "aggregate.csv")) as f2:
        strip = lambda rows: [r for r in rows if "wall" not in r and "real_time_factor" not in r]
        if strip(f1.read().splitlines()) != strip(f2.read().splitlines()):
            fail("aggregate.csv of GNU parallel differs from --jobs 2")
    print("GNU parallel ran the 4 printed command lines; runs.csv and aggregate.csv equal those of --jobs 2")

    # 4. A failed run is a row with its failure; the others still run.
    work = out_dir("sweep-failure")
    os.makedirs(work)
    nogains = os.path.join(work, "ch3_nogains.yaml")
    with open(CH3[0]) as f:
        text = f.read()
    with open(nogains, "w") as f:
        f.write("\n".join(l for l in text.splitlines() if not l.startswith("gains_file:"))
                .replace("name: ch3_fdi", "name: ch3_nogains"))
    proc, _ = resbed("sweep", CH3[0], nogains, "--seeds", "1", "--transport", "inproc", "--set", "duration=2",
                     "--out", os.path.join(work, "sweep"), "--jobs", "2")
    rows = {r["scenario"]: r for r in read_runs_csv(os.path.join(work, "sweep"))}
    if proc.returncode != 1 or rows["ch3_fdi"]["status"] != "ok" or rows["ch3_nogains"]["status"] != "failed" or \
            "no designed gains" not in rows["ch3_nogains"]["failure"]:
        fail(f"failed run: exit {proc.returncode}, rows {rows}")
    print("failed run row:", rows["ch3_nogains"]["failure"])

    # 5. Interrupted, then resumed.
    inter = out_dir("sweep-interrupt")
    cmd = [os.path.join(BIN, "resbed"), "sweep", CH3[0], "--seeds", "1-4", "--transport", "inproc",
           "--set", "duration=20", "--jobs", "1", "--out", inter]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not os.path.exists(os.path.join(inter, "runs/ch3_fdi/seed-2/launcher.log")):
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        fail("the interrupted sweep did not end")
    states = [r["status"] for r in read_runs_csv(inter)]
    if p.returncode != 1 or states[0] != "ok" or "not run" not in states or "ok" in states[2:]:
        fail(f"interrupted sweep: exit {p.returncode}, states {states}: {err}")
    proc, _ = resbed(*cmd[1:])
    if proc.returncode != 0 or "1 already complete, 3 to run" not in proc.stderr:
        fail(f"resumed sweep: {proc.returncode} {proc.stderr}")
    print("interrupted after the first run:", states, "; resumed: 3 runs to go, all ok")


class SlurmCluster:
    """A one-node Slurm cluster of Debian's slurm-wlm on this machine, everything in `folder`:
    a munge key and munged on its own socket, a generated slurm.conf, slurmctld and slurmd
    (root, inside the test's network namespace, so their ports meet nothing else). stop()
    ends the three daemons by their pids; nothing outside `folder` is written."""
    PROGRAMS = ("mungekey", "munged", "slurmctld", "slurmd", "sbatch", "sinfo")

    def __init__(self, folder):
        import shutil
        import socket
        missing = [p for p in self.PROGRAMS if shutil.which(p) is None and not os.path.exists("/usr/sbin/" + p)]
        if missing:
            print(f"SKIP: Slurm is not installed ({', '.join(missing)} missing; tools/install-deps.sh installs it)")
            sys.exit(77)
        if os.getuid() != 0:
            print("SKIP: a one-node Slurm cluster needs root (slurmd starts the jobs as their users)")
            sys.exit(77)
        self.folder = folder
        self.pids = []
        # Slurm binds its ports through getaddrinfo(AI_ADDRCONFIG), which finds nothing in a
        # namespace whose only address is 127.0.0.1: give this private namespace's lo a second
        # address (never outside a private namespace: there the host's addresses serve).
        if os.readlink("/proc/self/ns/net") != os.readlink(f"/proc/{os.getppid()}/ns/net"):
            subprocess.run(["ip", "addr", "add", "10.254.0.1/32", "dev", "lo"], check=True)
        for sub in ("munge", "state", "spool", "log"):
            os.makedirs(os.path.join(folder, sub), mode=0o700)
        munge = os.path.join(folder, "munge")
        self.socket = os.path.join(munge, "munge.socket")
        subprocess.run(["mungekey", "-c", "-k", os.path.join(munge, "munge.key")], check=True)
        subprocess.run(["munged", "-f", "--key-file", os.path.join(munge, "munge.key"), "--socket", self.socket,
                        "--pid-file", os.path.join(munge, "munged.pid"), "--log-file", os.path.join(munge, "munged.log"),
                        "--seed-file", os.path.join(munge, "munged.seed")], check=True)
        self.pids.append(self._pid(os.path.join(munge, "munged.pid")))
        host = socket.gethostname().split(".")[0]
        self.conf = os.path.join(folder, "slurm.conf")
        with open(self.conf, "w") as f:
            f.write(f"""ClusterName=resbedtest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort=26817
SlurmdPort=26818
AuthType=auth/munge
AuthInfo=socket={self.socket}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={folder}/state
SlurmdSpoolDir={folder}/spool
SlurmctldPidFile={folder}/slurmctld.pid
SlurmdPidFile={folder}/slurmd.pid
SlurmctldLogFile={folder}/log/slurmctld.log
SlurmdLogFile={folder}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
ReturnToService=2
NodeName={host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""")
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        try:
            for daemon, pid_file in (("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid")):
                args = [daemon, "-f", self.conf] + (["-i"] if daemon == "slurmctld" else [])
                subprocess.run(args, check=True, env=self.env)
                self.pids.append(self._pid(os.path.join(folder, pid_file)))
        except (OSError, subprocess.CalledProcessError) as e:
            self.stop()
            fail(f"the one-node Slurm cluster did not start ({e}); see {folder}/log")
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:  # polling: the node registers with the controller on its own
            proc = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=self.env)
            if proc.stdout.strip() == "idle":
                return
            time.sleep(0.5)
        self.stop()
        fail(f"the one-node Slurm cluster did not come up: sinfo says {proc.stdout!r} {proc.stderr!r}")

    @staticmethod
    def _pid(path):
        deadline = time.monotonic() + 30
        while not os.path.exists(path) and time.monotonic() < deadline:  # the daemon writes it once it forked
            time.sleep(0.05)
        if not os.path.exists(path):
            raise OSError(f"no {path} after 30 s")
        with open(path) as f:
            return int(f.read().strip())

    def stop(self):
        for pid in reversed(self.pids):
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for pid in reversed(self.pids):
            deadline = time.monotonic() + 30
            while os.path.exists(f"/proc/{pid}") and time.monotonic() < deadline:
                time.sleep(0.05)


@case(timeout=600)
def sweep_slurm():
    """The Slurm routes of docs/sweeps.md, for real: a one-node Slurm cluster runs the --dry-run
    lines of a shortened sweep as a job array (sbatch --array --wait), and `resbed sweep --slurm
    --wait` submits the same sweep itself; --collect after the first and the tables of the second
    are the runs.csv and aggregate.csv of --jobs 2, the failed array tasks failed runs with their
    reason. A second --slurm submits only the runs not complete, and none while an array it
    submitted is pending; sbatch refusing the array, no sbatch on PATH and --slurm with --jobs are
    refused with exit 2."""
    import json
    work = out_dir("sweep-slurm")
    os.makedirs(work)
    nogains = os.path.join(work, "ch3_nogains.yaml")
    with open(CH3[0]) as f:
        text = f.read()
    with open(nogains, "w") as f:
        f.write("\n".join(l for l in text.splitlines() if not l.startswith("gains_file:"))
                .replace("name: ch3_fdi", "name: ch3_nogains"))
    grid = ["sweep", CH3[0], nogains, "--seeds", "1-2", "--transport", "inproc", "--set", "duration=2"]
    by_jobs, by_slurm, by_submit = (os.path.join(work, d) for d in ("jobs", "slurm", "submit"))
    proc, _ = resbed(*grid, "--jobs", "2", "--out", by_jobs)
    if proc.returncode != 1:
        fail(f"--jobs 2 sweep with a failing scenario exited {proc.returncode}: {proc.stderr}")
    # Refused before anything is written: no sbatch on PATH, --slurm with --jobs.
    proc, _ = resbed(*grid, "--out", by_submit, "--slurm", env=dict(os.environ, PATH="/nonexistent"))
    if proc.returncode != 2 or "--slurm: no sbatch on PATH" not in proc.stderr or os.path.exists(by_submit):
        fail(f"--slurm without sbatch on PATH: exit {proc.returncode}: {proc.stderr}")
    proc, _ = resbed(*grid, "--out", by_submit, "--slurm", "--jobs", "2")
    if proc.returncode != 2 or "excludes" not in proc.stderr or os.path.exists(by_submit):
        fail(f"--slurm with --jobs: exit {proc.returncode}: {proc.stderr}")
    proc, _ = resbed(*grid, "--out", by_slurm, "--dry-run")
    commands = os.path.join(work, "commands.txt")
    with open(commands, "w") as f:
        f.write(proc.stdout)
    if proc.returncode != 0 or len(proc.stdout.splitlines()) != 4:
        fail(f"--dry-run: {proc.returncode} {proc.stdout} {proc.stderr}")
    script = os.path.join(work, "run-one.sh")
    with open(script, "w") as f:  # the recipe of docs/sweeps.md
        f.write(f"#!/bin/sh\neval \"$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" {commands})\"\n")
    cluster = SlurmCluster(os.path.join(work, "cluster"))
    try:
        array = subprocess.run(["sbatch", "--wait", "--array=1-4", "-D", work, "-o", os.path.join(work, "task-%a.out"),
                                script], capture_output=True, text=True, env=cluster.env, timeout=400)
        # The submit mode: the same sweep, at most 2 tasks at a time, an sbatch option passed on.
        submit, _ = resbed(*grid, "--out", by_submit, "--slurm", "--wait", "--slurm-max-running", "2",
                           "--sbatch-arg=--time=00:10:00", env=cluster.env, timeout=400)
        # Resumption: a second call submits the two runs that failed, and only them.
        again, _ = resbed(*grid, "--out", by_submit, "--slurm", "--wait", env=cluster.env, timeout=400)
        # While an array of this sweep directory is pending (held), --slurm refuses to submit its runs again.
        held, _ = resbed(*grid, "--out", by_submit, "--slurm", "--sbatch-arg=--hold", env=cluster.env)
        twice, _ = resbed(*grid, "--out", by_submit, "--slurm", env=cluster.env)
        if held.stdout.strip().isdigit():
            subprocess.run(["scancel", held.stdout.strip()], env=cluster.env, check=True)
        # sbatch refusing the array (an unknown partition): nothing submitted, its words in the message.
        refused, _ = resbed(*grid, "--out", by_submit, "--slurm", "--sbatch-arg=--partition=nosuch", env=cluster.env)
    finally:
        cluster.stop()
    if array.returncode == 0 or "Submitted batch job" not in array.stdout:
        fail(f"sbatch --wait of an array with failing tasks exited {array.returncode}: {array.stdout} {array.stderr}")
    proc, _ = resbed(*grid, "--out", by_slurm, "--collect")
    if proc.returncode != 1 or "2 ok (2 complete before this call), 2 failed, 0 not run" not in proc.stderr:
        fail(f"--collect after the Slurm array: {proc.returncode} {proc.stderr}")
    if submit.returncode != 1 or not submit.stdout.strip().isdigit() or \
            "4 runs: 2 ok (0 complete before this call), 2 failed, 0 not run" not in submit.stderr:
        fail(f"--slurm --wait exited {submit.returncode}: {submit.stdout} {submit.stderr}")
    jobs = timing_free(read_runs_csv(by_jobs))
    with open(os.path.join(by_jobs, "aggregate.csv")) as f:
        jobs_aggregate = [r for r in f.read().splitlines() if "wall" not in r and "real_time_factor" not in r]
    for how, path in (("the Slurm array of the recipe", by_slurm), ("resbed sweep --slurm --wait", by_submit)):
        rows = timing_free(read_runs_csv(path))
        if rows != jobs:
            fail(f"the runs of {how} differ from those of --jobs 2:\n{jobs}\n{rows}")
        failed = [r for r in rows if r["status"] == "failed"]
        if len(failed) != 2 or not all("no designed gains" in r["failure"] and r["exit_code"] == "1" for r in failed):
            fail(f"the failed array tasks of {how}: {failed}")
        with open(os.path.join(path, "aggregate.csv")) as f:
            if [r for r in f.read().splitlines() if "wall" not in r and "real_time_factor" not in r] != jobs_aggregate:
                fail(f"aggregate.csv of {how} differs from --jobs 2")
    with open(os.path.join(by_submit, "slurm", "submissions.json")) as f:
        submissions = json.load(f)
    failed_ids = [r["run"] for r in read_runs_csv(by_submit) if r["status"] == "failed"]
    if [s["runs"] for s in submissions] != [[r["run"] for r in jobs], failed_ids, failed_ids] or \
            [s["job_id"] for s in submissions] != [p.stdout.strip() for p in (submit, again, held)]:
        fail(f"submissions.json after the --slurm calls: {submissions}; job ids printed: {submit.stdout} {again.stdout}")
    with open(os.path.join(by_submit, "slurm", "commands-2.txt")) as f:
        if len(f.read().splitlines()) != 2:
            fail("the second --slurm did not submit exactly the 2 runs not complete")
    if again.returncode != 1 or "4 runs: 2 ok (2 complete before this call), 2 failed, 0 not run" not in again.stderr:
        fail(f"the second --slurm --wait exited {again.returncode}: {again.stderr}")
    if held.returncode != 0 or twice.returncode != 2 or twice.stdout or \
            f"job array {held.stdout.strip()}_[1-2], submitted before from this sweep directory, is still pending" \
            not in twice.stderr:
        fail(f"--slurm while the held array {held.stdout.strip()} was pending: exit {twice.returncode}: {twice.stderr}")
    if refused.returncode != 2 or "sbatch refused the job array" not in refused.stderr or \
            "invalid partition" not in refused.stderr.lower() or refused.stdout:
        fail(f"--slurm with an unknown partition: exit {refused.returncode}: {refused.stdout} {refused.stderr}")
    print("a one-node Slurm cluster ran the 4 printed lines as a job array, and resbed sweep --slurm --wait submitted "
          "the same sweep (job", submissions[0]["job_id"], "then the 2 failed runs again as job",
          submissions[1]["job_id"], "); runs.csv and aggregate.csv equal those of --jobs 2; failed task:",
          failed[0]["failure"], "; sbatch refusing:", refused.stderr.strip().splitlines()[-1])
