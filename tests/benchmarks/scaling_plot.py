#!/usr/bin/env python3
"""The table and plot of how cost grows, from the JSON output of tests/benchmarks/scaling_benchmark.cc.

    scaling_plot.py RESULTS.json [MORE.json ...] [--table TABLE.md] [--plot PLOT.png]

RESULTS.json is what `scaling_benchmark --benchmark_out=RESULTS.json --benchmark_out_format=json` writes;
with several files a case of a later one replaces the case of the same name in an earlier one (a subset
run again, or run with other flags).
The markdown tables (evaluation, gd epoch, ls_conclusions, the issue's goals) go to TABLE.md, or to
standard output without --table; the plot (matplotlib, Agg; log-log: time per point against the rules,
batch and gd time against the samples, ls fit time against the samples, ls peak memory against the
rules) to PLOT.png. Run it with an interpreter that has matplotlib (Debian's /usr/bin/python3); without
--plot it needs none.

Every case is read from its benchmark name, <family>/<m>x<n>[/samples:<N>][/<variant>:<value>], so cases
skipped with an error (a fit refused for memory) keep their place: their cell says `skipped` with a
numbered note quoting the benchmark's message. Times are the benchmark's CPU time per iteration, but the
wall time for a case run with UseRealTime (name ending in /real_time: the thread-count variants, whose
other threads the CPU time of the benchmark thread would not count). A cell of a case that was not run
(above the run's caps) is `—`.

Bad input (a file that is not the benchmark's JSON, an output path that is the input) ends with
`scaling_plot.py: error: ...` and exit status 2, and nothing is written.
"""
import argparse
import json
import math
import os
import sys

UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
FAMILIES = ("single", "fuzzylite", "batch", "gd_epoch", "ls_conclusions")


class BadInput(Exception):
    pass


class Case:
    """One benchmark of the JSON: its family, model shape, samples, variant and what it measured."""

    def __init__(self, entry, path):
        name = entry.get("name")
        if not isinstance(name, str):
            raise BadInput("%s: a benchmark without a name: expected the output of scaling_benchmark" % path)
        self.name = name
        parts = name.split("/")
        self.real_time = parts[-1] == "real_time"
        while parts[-1] in ("real_time", "process_time"):  # Google Benchmark's suffixes of the timing
            parts = parts[:-1]
        if len(parts) < 2 or parts[0] not in FAMILIES or "x" not in parts[1]:
            raise BadInput("%s: benchmark '%s': expected <family>/<inputs>x<sets>[/samples:N]..., family one of %s"
                           % (path, name, ", ".join(FAMILIES)))
        self.family = parts[0]
        try:
            self.inputs, self.sets = (int(v) for v in parts[1].split("x"))
        except ValueError:
            raise BadInput("%s: benchmark '%s': '%s' is not <inputs>x<sets>" % (path, name, parts[1]))
        self.rules = self.sets ** self.inputs
        self.samples = 0
        variant = []
        for part in parts[2:]:
            key, sep, value = part.partition(":")
            if not sep:
                raise BadInput("%s: benchmark '%s': '%s' is not key:value" % (path, name, part))
            if key == "samples":
                self.samples = int(value)
            else:
                variant.append((key, value))
        self.variant = tuple(variant)
        self.error = entry.get("error_message") if entry.get("error_occurred") else None
        self.counters = {k: v for k, v in entry.items() if isinstance(v, (int, float))}
        self.seconds = None
        if self.error is None:
            unit = entry.get("time_unit")
            if unit not in UNIT_SECONDS or not isinstance(entry.get("cpu_time"), (int, float)):
                raise BadInput("%s: benchmark '%s': no cpu_time with a time_unit of ns, us, ms or s" % (path, name))
            time = entry["real_time"] if self.real_time else entry["cpu_time"]
            self.seconds = time * UNIT_SECONDS[unit]

    @property
    def shape(self):
        return (self.inputs, self.sets)


def load(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise BadInput("%s: cannot read: %s" % (path, e.strerror))
    except ValueError as e:
        raise BadInput("%s: not JSON (%s): expected the output of scaling_benchmark --benchmark_format=json" % (path, e))
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        raise BadInput("%s: no 'benchmarks' list: expected the output of scaling_benchmark --benchmark_format=json"
                       % path)
    cases = [Case(b, path) for b in doc["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    if not cases:
        raise BadInput("%s: no benchmark runs" % path)
    return cases, context_line(doc.get("context", {}), cases)


def context_line(context, cases):
    """Where and when the run was measured (the JSON's context), and how long its cases took."""
    load_avg = context.get("load_avg") or []
    loops = sum(c.seconds * c.counters.get("iterations", 1) for c in cases if c.error is None)
    return "Measured %s on %s: %s CPUs at %s MHz, load average %s%s; %d cases, %s in their timed loops." % (
        str(context.get("date", "?"))[:16].replace("T", " "), context.get("host_name", "?"),
        context.get("num_cpus", "?"), context.get("mhz_per_cpu", "?"),
        " / ".join("%.1f" % v for v in load_avg) or "?",
        " (1, 5, 15 min) when it started" if load_avg else "", len(cases), fmt_time(loops))


def fmt_time(seconds):
    for limit, scale, unit in ((1e-6, 1e9, "ns"), (1e-3, 1e6, "µs"), (1.0, 1e3, "ms")):
        if seconds < limit:
            return "%.3g %s" % (seconds * scale, unit)
    return "%.3g s" % seconds


def fmt_bytes(count):
    if count is None or not math.isfinite(count):
        return "n/a"
    for limit, scale, unit in ((1e6, 1e3, "kB"), (1e9, 1e6, "MB")):
        if count < limit:
            return "%.3g %s" % (count / scale, unit)
    return "%.3g GB" % (count / 1e9)


def fmt_samples(n):
    exponent = math.log10(n)
    if abs(exponent - round(exponent * 2) / 2) < 1e-3:
        return "10^%g" % (round(exponent * 2) / 2)
    return "{:,}".format(n)


def variant_label(variant):
    words = []
    for key, value in variant:
        if key == "threads":
            words.append("%s thread%s, wall time" % (value, "" if value == "1" else "s"))
        else:
            words.append("%s %s" % (key, value))
    return ", ".join(words)


def row_label(shape, variant):
    label = "%d × %d" % shape
    return label + (" (%s)" % variant_label(variant) if variant else "")


class Notes:
    """Numbered notes for skipped cases, one per distinct message."""

    def __init__(self):
        self.messages = []

    def cell(self, case):
        if case.error not in self.messages:
            self.messages.append(case.error)
        return "skipped [%d]" % (self.messages.index(case.error) + 1)

    def lines(self):
        return ["- [%d] %s" % (i + 1, m) for i, m in enumerate(self.messages)]


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def rows_of(cases, families):
    keys = sorted({(c.rules, c.shape, c.variant) for c in cases if c.family in families})
    return [(shape, variant) for _, shape, variant in keys]


def find(cases, family, shape, variant, samples=0):
    for c in cases:
        if c.family == family and c.shape == shape and c.variant == variant and c.samples == samples:
            return c
    return None


def evaluation_table(cases, notes):
    samples = sorted({c.samples for c in cases if c.family == "batch"})
    header = (["inputs × sets", "rules", "single point", "fuzzylite", "fuzzylite / nfdrive"] +
              ["batch, per point, N = %s" % fmt_samples(n) for n in samples])
    rows = []
    for shape, variant in rows_of(cases, ("single", "fuzzylite", "batch")):
        row = [row_label(shape, variant), "{:,}".format(shape[1] ** shape[0])]
        single = find(cases, "single", shape, variant)
        peer = find(cases, "fuzzylite", shape, variant)
        row.append("—" if single is None else notes.cell(single) if single.error else fmt_time(single.seconds))
        if peer is None:
            row += ["—", "—"]
        elif peer.error:
            row += [notes.cell(peer), ""]
        else:
            row += [fmt_time(peer.seconds), "%.0f×" % peer.counters.get("ratio", float("nan"))]
        for n in samples:
            c = find(cases, "batch", shape, variant, n)
            row.append("—" if c is None else notes.cell(c) if c.error else fmt_time(c.seconds / n))
        rows.append(row)
    return table(header, rows)


def samples_table(cases, family, notes, cell):
    samples = sorted({c.samples for c in cases if c.family == family})
    header = ["inputs × sets", "rules"] + ["N = %s" % fmt_samples(n) for n in samples]
    rows = []
    for shape, variant in rows_of(cases, (family,)):
        row = [row_label(shape, variant), "{:,}".format(shape[1] ** shape[0])]
        for n in samples:
            c = find(cases, family, shape, variant, n)
            row.append("—" if c is None else notes.cell(c) if c.error else cell(c))
        rows.append(row)
    return table(header, rows)


def ls_cell(case):
    return "%s, %s (est. %s)" % (fmt_time(case.seconds), fmt_bytes(case.counters.get("peak_bytes")),
                                 fmt_bytes(case.counters.get("estimate_bytes")))


GOALS = (  # the goals that this benchmark measures: family, shape, samples, seconds, bytes
    ("ls_conclusions", (7, 5), 20000, 30.0, 4e9),
    ("gd_epoch", (8, 5), 20000, 5.0, None),
    ("ls_conclusions", (6, 5), 20000, 10.0, None),
)


def goal_lines(cases):
    lines = []
    for family, shape, samples, seconds, memory in GOALS:
        for c in cases:
            if c.family != family or c.shape != shape or c.samples != samples:
                continue
            goal = "≤ %g s" % seconds + (" and ≤ %s" % fmt_bytes(memory) if memory else "")
            what = "%s %s on %s samples%s" % (row_label(shape, ()), family, "{:,}".format(samples),
                                              " (%s)" % variant_label(c.variant) if c.variant else "")
            if c.error:
                lines.append("- %s: skipped: %s (goal %s: MISSED)" % (what, c.error, goal))
                continue
            peak = c.counters.get("peak_bytes")
            met = c.seconds <= seconds and (memory is None or (peak is not None and peak <= memory))
            measured = fmt_time(c.seconds) + (", peak %s" % fmt_bytes(peak) if memory else "")
            lines.append("- %s: %s (goal %s: %s)" % (what, measured, goal, "met" if met else "MISSED"))
    return lines


def markdown(cases, contexts=()):
    notes = Notes()
    out = list(contexts) + ([""] if contexts else [])
    if any(c.family in ("single", "fuzzylite", "batch") for c in cases):
        out += ["Evaluation (eq. 5), CPU time per point:", ""] + evaluation_table(cases, notes) + [""]
    if any(c.family == "gd_epoch" for c in cases):
        out += ["One gd epoch (eq. 35, TunableModel::ConsequentGradientEpoch) over N samples:", ""]
        out += samples_table(cases, "gd_epoch", notes, lambda c: fmt_time(c.seconds)) + [""]
    if any(c.family == "ls_conclusions" for c in cases):
        out += ["One ls_conclusions fit on N samples: time, measured peak memory (the learner's estimate):", ""]
        out += samples_table(cases, "ls_conclusions", notes, ls_cell) + [""]
    goals = goal_lines(cases)
    if goals:
        out += ["The issue's goals:", ""] + goals + [""]
    if notes.messages:
        out += ["Skipped:", ""] + notes.lines() + [""]
    return "\n".join(out)


def plot(cases, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    ok = [c for c in cases if c.error is None]
    shapes = sorted({c.shape for c in ok}, key=lambda s: (s[1] ** s[0], s))
    cmap = plt.get_cmap("viridis")
    color = {s: cmap(i / max(1, len(shapes) - 1)) for i, s in enumerate(shapes)}

    def series(family, variant, samples=None, value=lambda c: c.seconds):
        pts = sorted((c.rules, value(c)) for c in ok if c.family == family and c.variant == variant and
                     (samples is None or c.samples == samples))
        return [p[0] for p in pts], [p[1] for p in pts]

    ax = axes[0][0]
    reference = 10000 if any(c.samples == 10000 for c in ok) else max([c.samples for c in ok] + [1])
    for family, label, marker, samples, per in (
            ("single", "single point", "o", None, 1), ("fuzzylite", "fuzzylite, single point", "s", None, 1),
            ("batch", "batch, N = %s" % fmt_samples(reference), "^", reference, reference),
            ("gd_epoch", "gd epoch per sample, N = %s" % fmt_samples(reference), "v", reference, reference)):
        for variant in sorted({c.variant for c in ok if c.family == family}):
            x, y = series(family, variant, samples, lambda c: c.seconds / per)
            if x:
                ax.loglog(x, y, marker=marker, label=label + (" (%s)" % variant_label(variant) if variant else ""))
    ax.set(xlabel="rules", ylabel="CPU time per point [s]", title="evaluation and eq. (35) against the rules")

    ax = axes[0][1]
    for family, style in (("batch", "-"), ("gd_epoch", "--")):
        for shape in shapes:
            pts = sorted((c.samples, c.seconds) for c in ok if c.family == family and c.shape == shape and
                         not c.variant)
            if pts:
                ax.loglog(*zip(*pts), style, marker=".", color=color[shape],
                          label=row_label(shape, ()) if family == "batch" else None)
    ax.set(xlabel="samples N", ylabel="CPU time [s]", title="batch (solid) and gd epoch (dashed) against N")

    ax = axes[1][0]
    for shape in shapes:
        for variant in sorted({c.variant for c in ok if c.family == "ls_conclusions" and c.shape == shape}):
            pts = sorted((c.samples, c.seconds) for c in ok if c.family == "ls_conclusions" and
                         c.shape == shape and c.variant == variant)
            ax.loglog(*zip(*pts), "-" if not variant else ":", marker="o", color=color[shape],
                      label=row_label(shape, variant))
    ax.set(xlabel="samples N", ylabel="CPU time [s]", title="ls_conclusions fit against N")

    ax = axes[1][1]
    for key, label, marker in (("peak_bytes", "measured peak", "o"), ("estimate_bytes", "estimate", "x")):
        for variant in sorted({c.variant for c in ok if c.family == "ls_conclusions"}):
            pts = sorted((c.rules, c.counters[key]) for c in ok if c.family == "ls_conclusions" and
                         c.variant == variant and math.isfinite(c.counters.get(key, float("nan"))))
            if pts:
                ax.loglog(*zip(*pts), marker, label=label + (" (%s)" % variant_label(variant) if variant else ""))
    ax.set(xlabel="rules", ylabel="bytes", title="ls_conclusions memory against the rules (every N)")

    for ax in fig.axes:
        handles = ax.get_legend_handles_labels()[0]
        if handles:
            ax.legend(fontsize=6, ncol=2 if len(handles) > 8 else 1)
        ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


def same_file(a, b):
    return os.path.exists(b) and os.path.samefile(a, b)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="the JSON of scaling_benchmark --benchmark_out")
    parser.add_argument("--table", help="write the markdown tables here (default: standard output)")
    parser.add_argument("--plot", help="write the plot here (PNG)")
    args = parser.parse_args(argv)
    try:
        for out in (args.table, args.plot):
            if out and any(same_file(results, out) for results in args.results):
                raise BadInput("%s: is an input; an output never replaces it" % out)
        by_name, contexts = {}, []
        for results in args.results:
            cases, context = load(results)
            contexts.append(context)
            for case in cases:
                by_name.pop(case.name, None)
                by_name[case.name] = case
        cases = list(by_name.values())
        text = markdown(cases, contexts)
    except BadInput as e:
        print("scaling_plot.py: error: %s" % e, file=sys.stderr)
        return 2
    if args.plot:
        try:
            plot(cases, args.plot)
        except ImportError as e:
            print("scaling_plot.py: error: %s cannot import matplotlib (%s): run it with an interpreter that has "
                  "it (Debian's /usr/bin/python3 with python3-matplotlib)" % (sys.executable, e), file=sys.stderr)
            return 2
    if args.table:
        tmp = args.table + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, args.table)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
