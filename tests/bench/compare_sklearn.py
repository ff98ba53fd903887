#!/usr/bin/env python3
"""fapbayes against scikit-learn's GaussianNB, in one run, on the same data.

usage: tests/bench/compare_sklearn.py [BUILD_DIR]   (default: build)

1. `fapbayes synth --format fapcsv` writes 100,000 labelled FAP rows (33 FAPs,
   6 classes) drawn from the shipped CK+ model.
2. In-process: fapbayes (tests/bench/fapcsv_bench) and GaussianNB fit and
   predict on that matrix, best of 5; 10-fold CV of 10,000 rows (every 10th);
   the shared covariance against LinearDiscriminantAnalysis(solver="lsqr").
3. Whole-process on 200,004 rows: `fapbayes train` + `fapbayes classify`
   (posteriors written as CSV), against python3 processes that read the CSV
   with np.loadtxt and fit LDA and write posteriors (the same work), or fit
   GaussianNB and write labels (the issue's baseline).
4. Files to emotions: 20,000 CK+ text pairs from `fapbayes synth`, read,
   measured, classified and written as CSV by `fapbayes classify` (second
   run, warm page cache), on every core and on one thread; and the peak
   memory of classify and extract for 2,000, 20,000 and 200,000 pairs.
5. Scaling of predict with samples (10^3..10^6) and FAPs (33..500):
   pipeline_bench against GaussianNB.predict on matrices of the same shape.
Every figure is printed with the ratio that matters (machines are noisy;
only ratios within one run mean anything).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.model_selection import GroupKFold, cross_val_predict
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.naive_bayes import GaussianNB

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
FAPBAYES = os.path.join(BUILD, "fapbayes")
MODEL = os.path.join(ROOT, "models", "ckplus.json")


def run(args, **kw):
    t0 = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)
    return time.perf_counter() - t0


def peak_rss_mb(args):
    """Peak resident memory of a command (MiB), measured by tests/bench/peak_rss:
    a child forked from this Python process would report Python's own peak."""
    out = subprocess.run([os.path.join(BUILD, "tests", "bench", "peak_rss")] + args, check=True, capture_output=True, text=True).stdout
    return int(out) / 1024.0


def best(n, f):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def read_table(path):
    import csv
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = [i for i, c in enumerate(header) if c.startswith("f")]
        ys, groups, xs = [], [], []
        for r in reader:
            ys.append(r[2])
            groups.append(r[1])
            xs.append([float(r[i]) for i in cols])
    return np.array(xs), np.array(ys), np.array(groups)


def main():
    tmp = tempfile.mkdtemp(prefix="fapbayes_compare_")
    data = os.path.join(tmp, "d100k")
    run([FAPBAYES, "synth", "--model", MODEL, "--format", "fapcsv", "--per-class", "16667", "--subjects", "500", "--out", data, "--seed", "3"])
    csv_path = data  # fapcsv: --out is the table itself

    # In-process.
    ours = json.loads(subprocess.run([os.path.join(BUILD, "tests", "bench", "fapcsv_bench"), csv_path], check=True, capture_output=True, text=True).stdout)
    x, y, groups = read_table(csv_path)
    model = GaussianNB()
    fit = best(5, lambda: model.fit(x, y))
    predict = best(5, lambda: model.predict(x))
    proba = best(5, lambda: model.predict_log_proba(x))
    x10, y10, g10 = x[::10][:10000], y[::10][:10000], groups[::10][:10000]  # as fapbayes: every 10th row, all classes
    cv = best(5, lambda: cross_val_predict(GaussianNB(), x10, y10, groups=g10, cv=GroupKFold(10)))
    n = ours["samples"]
    print(f"data: {n} samples x {ours['faps']} FAPs, 6 classes (fapbayes synth from the CK+ model)")
    print("\nin-process (best of 5)              fapbayes      scikit-learn   ratio (sklearn / fapbayes)")
    print(f"  train / fit                      {ours['train_s']*1e3:9.2f} ms  {fit*1e3:12.2f} ms   {fit/ours['train_s']:8.1f}x")
    print(f"  predict (labels)                 {ours['predict_s']*1e3:9.2f} ms  {predict*1e3:12.2f} ms   {predict/ours['predict_s']:8.1f}x")
    print(f"    samples per second             {n/ours['predict_s']/1e6:9.2f} M   {n/predict/1e6:12.2f} M")
    print(f"  posteriors / predict_log_proba   {ours['classify_s']*1e3:9.2f} ms  {proba*1e3:12.2f} ms   {proba/ours['classify_s']:8.1f}x")
    print(f"  10-fold CV of 10,000 samples     {ours['cv10_s']*1e3:9.2f} ms  {cv*1e3:12.2f} ms   {cv/ours['cv10_s']:8.1f}x"
          f"   (accuracy {ours['cv10_accuracy']:.4f}, {len(set(y10))} classes, {len(set(g10))} subjects)")
    lda = LinearDiscriminantAnalysis(solver="lsqr").fit(x, y)
    lda_predict = best(5, lambda: lda.predict(x))
    lda_proba = best(5, lambda: lda.predict_log_proba(x))
    print("\nshared covariance (fapbayes default) against LinearDiscriminantAnalysis(solver='lsqr'), same matrix, best of 5")
    print(f"  predict (labels)                 {ours['shared_predict_s']*1e3:9.2f} ms  {lda_predict*1e3:12.2f} ms   {lda_predict/ours['shared_predict_s']:8.1f}x"
          f"   (accuracy {ours['shared_accuracy']:.4f} against {np.mean(lda.predict(x) == y):.4f})")
    print(f"    samples per second             {n/ours['shared_predict_s']/1e6:9.2f} M   {n/lda_predict/1e6:12.2f} M")
    print(f"  posteriors / predict_log_proba   {ours['shared_classify_s']*1e3:9.2f} ms  {lda_proba*1e3:12.2f} ms   {lda_proba/ours['shared_classify_s']:8.1f}x")

    # Whole-process, on 200,000 rows: train, then classify with posteriors written as CSV.
    data2 = os.path.join(tmp, "d200k")
    run([FAPBAYES, "synth", "--model", MODEL, "--format", "fapcsv", "--per-class", "33334", "--subjects", "500", "--out", data2, "--seed", "3"])
    csv2 = data2  # synth --format fapcsv writes the table itself at --out
    model_path = os.path.join(tmp, "m.json")
    ours_train = run([FAPBAYES, "train", csv2, "-o", model_path])
    ours_classify = run([FAPBAYES, "classify", csv2, "--model", model_path, "-o", os.path.join(tmp, "p.csv")])
    ours_whole = ours_train + ours_classify
    # scikit-learn doing the same work: read the table, fit LDA (one shared covariance), posteriors written as CSV (6 digits, as fapbayes).
    same = ("import sys,numpy as np\nfrom sklearn.discriminant_analysis import LinearDiscriminantAnalysis as L\n"
            "p=sys.argv[1];h=open(p).readline().strip().split(',');c=[i for i,n in enumerate(h) if n.startswith('f')]\n"
            "x=np.loadtxt(p,delimiter=',',skiprows=1,usecols=c);m=np.loadtxt(p,delimiter=',',skiprows=1,usecols=[0,2,3],dtype=str)\n"
            "y=m[:,1];l=L(solver='lsqr').fit(x,y);q=l.predict_proba(x);k=l.classes_[q.argmax(1)]\n"
            "f=open(sys.argv[2],'w');f.write('id,true,predicted,intensity,'+','.join('p_'+e for e in l.classes_)+'\\n')\n"
            "for i in range(len(y)): f.write(m[i,0]+','+y[i]+','+k[i]+','+m[i,2]+','+','.join('%.6g'%v for v in q[i])+'\\n')\n")
    theirs_same = run([sys.executable, "-c", same, csv2, os.path.join(tmp, "sk.csv")])
    # The baseline: np.loadtxt + GaussianNB fit + predict + labels written.
    labels = ("import sys,numpy as np\nfrom sklearn.naive_bayes import GaussianNB\n"
              "p=sys.argv[1];h=open(p).readline().strip().split(',');c=[i for i,n in enumerate(h) if n.startswith('f')]\n"
              "x=np.loadtxt(p,delimiter=',',skiprows=1,usecols=c);y=np.loadtxt(p,delimiter=',',skiprows=1,usecols=[2],dtype=str)\n"
              "np.savetxt(sys.argv[2],GaussianNB().fit(x,y).predict(x),fmt='%s')\n")
    theirs_labels = run([sys.executable, "-c", labels, csv2, os.path.join(tmp, "sk-labels.csv")])
    print("\nwhole process on 200,004 rows (train, then classify with posteriors written as CSV)")
    print(f"  fapbayes {ours_whole:.2f} s (train {ours_train:.2f} s + classify {ours_classify:.2f} s)")
    print(f"  python3 + scikit-learn, the same work (loadtxt, LDA lsqr fit, predict_proba, CSV of posteriors): {theirs_same:.2f} s, ratio {theirs_same/ours_whole:.1f}x")
    print(f"  python3 + scikit-learn, loadtxt + GaussianNB fit + predict + labels written: {theirs_labels:.2f} s, ratio {theirs_labels/ours_whole:.1f}x")

    # Files to emotions, and memory against the number of samples.
    pairs = os.path.join(tmp, "pairs")
    run([FAPBAYES, "synth", "--model", MODEL, "--format", "ckplus", "--per-class", "3334", "--subjects", "200", "--pose", "--noise", "1", "--out", pairs])
    manifest = os.path.join(pairs, "synthetic-manifest.csv")
    with open(manifest) as f:
        lines = f.readlines()
    small = os.path.join(pairs, "small-manifest.csv")
    with open(small, "w") as f:
        f.writelines(lines[:2001])
    out = os.path.join(tmp, "pred.csv")
    classify = [FAPBAYES, "classify", manifest, "-o", out]
    run(classify)  # warm the page cache
    t = run(classify)
    t1 = run(classify + ["--threads", "1"])
    count = len(lines) - 1
    print(f"\nfiles to emotions: {count} CK+ text pairs read, measured, classified, written (process start included, warm page cache):")
    print(f"  every core ({os.cpu_count()}): {t:.2f} s, {count/t:.0f} pairs/s; one thread: {t1:.2f} s, {count/t1:.0f} pairs/s (target 20,000)")
    # Memory against the number of samples: 2,000, 20,004 and 200,040 rows
    # (the last lists every pair ten times: the rows stream whatever they name).
    huge = os.path.join(pairs, "huge-manifest.csv")
    header = lines[0].rstrip("\n").split(",")
    id_col = header.index("id") if "id" in header else None
    with open(huge, "w") as f:
        f.write(lines[0])
        for copy in range(10):
            for line in lines[1:]:
                if id_col is not None and copy:  # ids are unique in a manifest: each copy gets its own
                    cells = line.rstrip("\n").split(",")
                    cells[id_col] += f"_copy{copy}"
                    line = ",".join(cells) + "\n"
                f.write(line)
    sizes = [("2,000", small), (f"{count:,}", manifest), (f"{10 * count:,}", huge)]
    for command in ("classify", "extract"):
        peaks = [peak_rss_mb([FAPBAYES, command, path, "-o", out]) for _, path in sizes]
        print(f"peak memory of {command}: " + ", ".join(f"{mib:.1f} MiB for {label} pairs" for (label, _), mib in zip(sizes, peaks)) +
              f" (x{peaks[2] / peaks[0]:.2f} for x{10 * count / 2000:.0f} the samples)")

    scaling()


def scaling():
    """Predict time against samples and FAPs: pipeline_bench's PredictBatch
    benchmarks and GaussianNB.predict on matrices of the same shapes (random
    values: neither classifier's time depends on them)."""
    bench = subprocess.run([os.path.join(BUILD, "tests", "bench", "pipeline_bench"), "--benchmark_filter=^BM_PredictBatch(Faps)?/",
                            "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    ours = {b["name"]: b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
            for b in json.loads(bench)["benchmarks"] if b.get("run_type", "iteration") == "iteration"}
    rng = np.random.default_rng(4)

    def sklearn_predict(n, f):
        x = rng.normal(0, 120, size=(n, f))
        y = np.arange(n) % 6
        m = GaussianNB().fit(x, y)
        return best(3 if n < 10**6 else 2, lambda: m.predict(x))

    print("\nscaling of predict (labels), in process; ns per sample and ratio sklearn / fapbayes")
    print("  samples x 33 FAPs   fapbayes ms   ns/sample   scikit-learn ms   ns/sample   ratio")
    for n in (10**3, 10**4, 10**5, 10**6):
        a, b = ours[f"BM_PredictBatch/{n}"], sklearn_predict(n, 33)
        print(f"  {n:>17,}   {a*1e3:11.3f}   {a/n*1e9:9.1f}   {b*1e3:15.3f}   {b/n*1e9:9.1f}   {b/a:5.1f}x")
    print("  100,000 x FAPs      fapbayes ms   ns/FAP/sample  scikit-learn ms ns/FAP/sample ratio")
    for f in (33, 66, 132, 264, 500):
        a, b = ours[f"BM_PredictBatchFaps/{f}"], sklearn_predict(10**5, f)
        print(f"  {f:>17}   {a*1e3:11.3f}   {a/1e5/f*1e9:9.2f}       {b*1e3:15.3f}   {b/1e5/f*1e9:9.2f}   {b/a:5.1f}x")


if __name__ == "__main__":
    main()
