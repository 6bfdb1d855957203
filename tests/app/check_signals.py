#!/usr/bin/python3
"""Ctrl-C and SIGTERM as a user sends them to the `isph` binary (issue 12): a run stops within a
step or two with exit 130, a complete checkpoint it can restart from and no temporary left; a
seepage solve (which installs no handler) ends at once and leaves no partial output."""
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

isph, cases, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)


def start(args):
    return subprocess.Popen([isph] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop_after(process, seconds, sig, within):
    """Sends sig after `seconds` (or once the process is done) and returns (code, wait in s)."""
    time.sleep(seconds)
    assert process.poll() is None, "the process ended before the signal: " + process.communicate()[1]
    sent = time.monotonic()
    process.send_signal(sig)
    try:
        process.wait(timeout=within)
    except subprocess.TimeoutExpired:
        process.kill()
        raise AssertionError(f"no exit {within} s after signal {sig}")
    return process.returncode, time.monotonic() - sent


def leftovers(directory):
    return glob.glob(os.path.join(directory, "**", "*.tmp.*"), recursive=True)


dam_break = os.path.join(cases, "dam_break", "case.yaml")
for sig in (signal.SIGINT, signal.SIGTERM):
    run = os.path.join(out, f"run_{sig.name}")
    # d_0 = 2 mm: about 10^4 particles, a few ms a step; 30 s of simulated time is far off.
    p = start(["run", dam_break, "-o", run, "--set", "isph.particle_spacing=0.002", "--set", "isph.end_time=30",
               "--threads", "1", "--progress", "0"])
    code, waited = stop_after(p, 4.0, sig, within=10.0)
    stdout, stderr = p.communicate()
    assert code == 130, (code, stderr)
    assert "interrupted by signal" in stdout, stdout
    summary = json.load(open(os.path.join(run, "summary.json")))
    assert summary["status"] == "interrupted", summary["status"]
    assert not leftovers(run), leftovers(run)
    # The checkpoint is whole: the run continues from it.
    again = subprocess.run([isph, "run", dam_break, "-o", run, "--restart", os.path.join(run, "checkpoint.h5"),
                            "--set", "isph.particle_spacing=0.002", "--set", f"isph.end_time={summary['simulated_time'] + 0.002}",
                            "--threads", "1", "--progress", "0"], capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    print(f"run, {sig.name}: exit 130 {waited:.2f} s after the signal at t = {summary['simulated_time']:.4f} s; restarted")

# The FE solve has no handler: the default action ends it at once, and nothing partial is left.
rockfill = os.path.join(cases, "rockfill_dam", "case.yaml")
seepage = os.path.join(out, "seepage")
p = start(["seepage", rockfill, "-o", seepage])
code, waited = stop_after(p, 3.0, signal.SIGINT, within=5.0)
p.communicate()
assert code == -signal.SIGINT, code
assert not os.path.exists(os.path.join(seepage, "summary.json"))
assert not leftovers(seepage), leftovers(seepage)
print(f"seepage, SIGINT: ended {waited:.2f} s after the signal, nothing written")
