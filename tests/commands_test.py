#!/usr/bin/env python3
"""The commands the README and docs show, run as a user would (short durations):

- every program with `--json -` prints the JSON alone on stdout (so `| jq` works);
- beatsync-live takes the last of a repeated option, as scripts/main.sh relies on ("options
  after the command go to beatsync-live"): a second --scenario replaces the script's default;
- the loop's nodes start from a system alone (no scenario) and print their resolved parameters.

Usage: commands_test.py BIN_DIR CONFIG_DIR
"""
import json
import os
import subprocess
import sys


def run(args, timeout=300):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout)


def main(bin_dir, config_dir):
    env_config = ["--config-dir", config_dir]
    failures = []

    def check(name, ok, detail=""):
        if not ok:
            failures.append(f"{name}: {detail}")

    def json_stdout(name, args):
        r = run(args)
        if r.returncode != 0:
            check(name, False, f"exit {r.returncode}: {r.stderr.strip()[-400:]}")
            return None
        try:
            return json.loads(r.stdout)
        except json.JSONDecodeError as e:
            check(name, False, f"stdout is not JSON alone ({e}): {r.stdout[:200]!r}")
            return None

    b = lambda p: os.path.join(bin_dir, p)
    j = json_stdout("sysid discretize --json -",
                    [b("beatsync-sysid"), "discretize", "--J", "-0.5264", "--B", "-16.2547", "--json", "-"])
    if j is not None:
        # Paper 000 eq. 25 (docs/algorithms.md): denominator 1, -0.8457, -0.8039, 0.6496.
        check("sysid discretize", abs(j["den"][1] + 0.8457) < 1e-4, f"den {j['den']}")
    j = json_stdout("bench track --json -", [b("beatsync-bench"), "track", "--scenario", "bowthorpe2016-us",
                                             "--duration", "8", "--json", "-"] + env_config)
    if j is not None:
        labels = [r["method"] for r in j["rows"]]
        check("bench track rows", "LQ-MPC, ECG-template" in labels, f"rows {labels}")
    j = json_stdout("bench predict --json -", [b("beatsync-bench"), "predict", "--scenario", "bowthorpe-multirate",
                                               "--duration", "8", "--json", "-"] + env_config)
    if j is not None:
        check("bench predict rows", len(j["rows"]) >= 2, f"rows {j['rows']}")
    j = json_stdout("ecg-eval --json -", [b("beatsync-ecg-eval"), "--synthetic", "--noise", "0.01", "--seeds", "1",
                                          "--json", "-"] + env_config)
    # Rhythm scoring on the records in tests/data: 119's bigeminy is found beat by beat.
    mitdb = os.path.join(os.path.dirname(config_dir.rstrip("/")), "tests", "data", "mitdb")
    j = json_stdout("ecg-eval --rhythm --json -", [b("beatsync-ecg-eval"), "--db", mitdb, "--records", "100,119",
                                                   "--rhythm", "--json", "-"])
    if j is not None:
        rec = {r["record"]: r for r in j["rhythm"]["records"]}
        check("ecg-eval --rhythm 119", rec["119"]["sensitivity_pct"] >= 99.0, f"{rec['119']}")
        total = j["rhythm"]["total"]
        check("ecg-eval --rhythm keys", all(k in total for k in
              ["sensitivity_pct", "false_alarms_per_hour", "delay_ms_median", "delay_ms_p95"]), f"{total}")
    # The arrhythmia scenario: the bench's rows go to FEEDBACK_ONLY at the first PVC (25.3 s).
    j = json_stdout("bench track mitdb119-bigeminy", [b("beatsync-bench"), "track", "--scenario", "mitdb119-bigeminy",
                                                     "--duration", "40", "--json", "-"] + env_config)
    if j is not None:
        s = j["rows"][-1].get("safety_monitor", {})
        check("bench track mitdb119-bigeminy", s.get("feedback_only_s", 0) > 5 and
              25.3 < s.get("first_feedback_only_s", 0) < 25.3 + 0.9, f"{s}")
    # A record that is not there is an error naming the file.
    r = run([b("beatsync-bench"), "track", "--scenario", "mitdb119-bigeminy", "--set", "arrhythmia.record=nowhere/999",
             "--duration", "8"] + env_config, timeout=60)
    check("scenario with a missing record", r.returncode == 2 and "nowhere/999.atr" in r.stderr,
          f"exit {r.returncode}: {r.stderr.strip()[-300:]}")

    # scripts/main.sh passes --scenario bowthorpe2016-us --duration 30 before the user's options.
    r = run([b("beatsync-live"), "--scenario", "bowthorpe2016-us", "--duration", "30", "--scenario", "no-such-scenario",
             "--duration", "20", "--no-plots", "--no-bench"] + env_config, timeout=60)
    check("beatsync-live repeated options", r.returncode == 2 and "no-such-scenario" in r.stderr
          and "At Most 1" not in r.stderr, f"exit {r.returncode}: {r.stderr.strip()[-300:]}")

    # The loop's nodes start from a system and their own parameters, with no scenario.
    for node, extra in [("beatsync-controller", ["--system", "bebek2007-ecg"]),
                        ("beatsync-motion-predictor", ["--system", "bowthorpe-multirate", "--method", "p-ecg-template"]),
                        ("beatsync-robot", ["--system", "bowthorpe2016-us"]),
                        ("beatsync-haptic-master", ["--system", "bowthorpe2016-us"])]:
        r = run([b(node), "--print-config"] + extra + env_config, timeout=30)
        check(f"{node} {' '.join(extra)}", r.returncode == 0, f"exit {r.returncode}: {r.stderr.strip()[-300:]}")
        r = run([b(node), "--scenario", "bowthorpe2016-us", "--print-config"] + extra + env_config, timeout=30)
        check(f"{node} --scenario", r.returncode == 2 and "--scenario" in r.stderr,
              f"a loop node took --scenario (exit {r.returncode})")
    # A method that names no file is a clear error naming the methods there are.
    r = run([b("beatsync-controller"), "--system", "bowthorpe2016-us", "--method", "no-such-method"] + env_config,
            timeout=30)
    check("unknown method", r.returncode == 2 and "no-such-method" in r.stderr and "lq-mpc-ecg-template" in r.stderr,
          f"exit {r.returncode}: {r.stderr.strip()[-300:]}")

    for f in failures:
        print("FAILED " + f, file=sys.stderr)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
