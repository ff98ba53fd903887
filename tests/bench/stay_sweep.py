#!/usr/bin/env python3
"""The timeline filter on synthetic scripts: filtered against raw per-frame labels.

usage: tests/bench/stay_sweep.py [BUILD_DIR] [SEEDS]   (default: build, 8)

For each script (six strong emotions; four mild ones), neutral reference
(auto, first, mean), --stay value and seed: `fapbayes animate --landmarks`
writes the script as a landmark sequence with the true label of each frame,
`fapbayes timeline` reads it, and the accuracy over the frames outside the
transitions' central halves is counted for the filtered emotion and for the
arg-max of the raw posteriors. Prints the mean accuracies (filtered / raw),
and how many runs the filter made worse than the raw labels. This is how
the README's --stay table was made.
"""
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
SEEDS = int(sys.argv[2]) if len(sys.argv) > 2 else 8
FAPBAYES = os.path.join(BUILD, "fapbayes")
SCRIPTS = {
    "strong": "neutral@0 anger:strong@1 neutral@2 disgust:strong@3 neutral@4 fear:strong@5 neutral@6 joy:strong@7 neutral@8 "
              "sadness:strong@9 neutral@10 surprise:strong@11 neutral@12",
    "mild": "neutral@0 joy:mild@1 neutral@2 sadness:mild@3 neutral@4 fear:mild@5 neutral@6 anger:mild@7 neutral@8",
}
EMOTIONS = ["anger", "disgust", "fear", "joy", "sadness", "surprise", "neutral"]


def run(args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def score(sequence, timeline):
    with open(sequence, newline="") as f:
        truth = [(r["true_emotion"], r["true_intensity"], r["in_transition"] == "1") for r in csv.DictReader(f, skipinitialspace=True)]
    with open(timeline, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(truth), (sequence, len(rows), len(truth))
    n = filtered = raw = 0
    for (emotion, _, transition), r in zip(truth, rows):
        if transition:
            continue
        n += 1
        filtered += r["emotion"] == emotion
        if r["raw_anger"] != "":
            raw += max(EMOTIONS, key=lambda e: float(r["raw_" + e])) == emotion
    return filtered / n, raw / n


def main():
    tmp = tempfile.mkdtemp(prefix="fapbayes_stay_")
    print(f"{SEEDS} seeds per cell; accuracy outside the transitions' central halves, filtered / raw (runs where filtered < raw)")
    for stay in ["0.01", "0.3", "0.5", "0.9"]:
        cells = []
        for neutral in ["auto", "first", "mean"]:
            for name, script in SCRIPTS.items():
                f_sum = r_sum = 0.0
                worse = 0
                for seed in range(1, SEEDS + 1):
                    seq = os.path.join(tmp, f"{name}-{seed}.csv")
                    if not os.path.exists(seq):
                        run([FAPBAYES, "animate"] + script.split() + ["-o", os.path.join(tmp, "a.fap"), "--landmarks", seq, "--seed", str(seed)])
                    out = os.path.join(tmp, "t.csv")
                    run([FAPBAYES, "timeline", seq, "--neutral", neutral, "--stay", stay, "-o", out])
                    f, r = score(seq, out)
                    f_sum, r_sum = f_sum + f, r_sum + r
                    worse += f < r
                cells.append(f"{neutral}, {name}: {f_sum / SEEDS:.3f} / {r_sum / SEEDS:.3f} ({worse})")
        print(f"--stay {stay}")
        for c in cells:
            print("  " + c)


if __name__ == "__main__":
    main()
