#!/usr/bin/env python3
"""Checks what `dasr stats --json`, `dasr fit --json` and `dasr export --wide` print against their
text forms and against computations of this script's own (tests/cli/commands_test.cc runs it).

  commands_check.py stats STATS_JSON STATS_TEXT NARROW_CSV
  commands_check.py fit FIT_JSON FIT_TEXT NARROW_CSV CAMPAIGN_SQLITE
  commands_check.py wide WIDE_CSV NARROW_CSV

Prints one line per disagreement and exits 1 if there was any; prints "ok: ..." and exits 0 if not.
Only the standard library: json (strict: NaN and Infinity are refused), csv, sqlite3, statistics.
"""
import csv
import json
import math
import re
import sqlite3
import statistics
import sys

problems = []
checked = 0


def check(condition, message):
    global checked
    checked += 1
    if not condition:
        problems.append(message)


def close(a, b, rel):
    """a and b agree to `rel` relative (None stands for a non-finite number)."""
    if a is None or b is None or not math.isfinite(a) or not math.isfinite(b):
        return (a is None or not math.isfinite(a)) and (b is None or not math.isfinite(b))
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def strict_json(path):
    def refuse(token):
        raise ValueError(f"{path}: {token} is not JSON (a non-finite number must be null)")
    with open(path) as f:
        return json.load(f, parse_constant=refuse)


def narrow_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(cell):
    return float(cell) if cell != "" else None


def text_number(token):
    return None if token in ("inf", "-inf", "nan") else float(token)


def spearman(x, y):
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(order):
            j = i
            while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2 + 1
            i = j + 1
        return r
    return statistics.correlation(ranks(x), ranks(y))


def input_column(rows, name):
    """A dispersed input per row as dasr stats correlates it: a scalar, a vector's common entry, or its norm."""
    key = name[: -len(" (norm)")] if name.endswith(" (norm)") else name
    values = []
    for r in rows:
        v = json.loads(r["inputs"])[key]
        if isinstance(v, list):
            v = math.sqrt(sum(x * x for x in v)) if name.endswith(" (norm)") else v[0]
        values.append(v)
    return values


def check_stats(json_path, text_path, csv_path):
    j = strict_json(json_path)
    text = open(text_path).read()
    rows = narrow_rows(csv_path)
    # Against the trial table.
    check(j["recorded"] == len(rows), f"recorded {j['recorded']}, the CSV has {len(rows)} rows")
    passed = sum(r["outcome"] == "pass" for r in rows)
    check(j["passed"] == passed, f"passed {j['passed']}, the CSV has {passed}")
    check(j["pass_rate"]["estimate"] == passed / len(rows), f"pass rate {j['pass_rate']['estimate']} != {passed}/{len(rows)}")
    check(j["pass_rate"]["lower"] <= j["pass_rate"]["estimate"] <= j["pass_rate"]["upper"], f"pass rate interval {j['pass_rate']}")
    for req in j["requirements"]:
        metric, op, limit = req["requirement"].split()
        ops = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b}
        met = sum(r[metric] != "" and ops[op](float(r[metric]), float(limit)) for r in rows)
        check(req["met"] == met and req["n"] == len(rows), f"{req['requirement']}: met {req['met']}/{req['n']}, the CSV: {met}")
    by_name = {m["name"]: m for m in j["metrics"]}
    for name in [c for c in rows[0].keys() if c in by_name]:
        values = [float(r[name]) for r in rows if r[name] != ""]
        m = by_name[name]
        check(m["n"] == len(values), f"{name}: n {m['n']}, the CSV has {len(values)} values")
        check(close(m["mean"]["estimate"], statistics.fmean(values), 1e-12), f"{name}: mean {m['mean']['estimate']} != {statistics.fmean(values)}")
        if len(values) > 1:
            sd, scale = statistics.stdev(values), max(abs(x) for x in values)  # round-off of a constant's sd: ~1e-16 scale
            check(abs(m["mean"]["sd"] - sd) <= 1e-9 * sd + 1e-14 * scale, f"{name}: sd {m['mean']['sd']} != {sd}")
        check(m["median"]["estimate"] in values and m["p95"]["estimate"] in values, f"{name}: median or p95 is not a sample")
    check(set(by_name) == {c for c in rows[0].keys() if c in by_name}, "a metric of the JSON is not a column of the CSV")
    for link in j["correlations"][:5]:
        x = input_column(rows, link["input"])
        if link["target"] == "failure":
            pairs = [(a, float(r["outcome"] != "pass")) for a, r in zip(x, rows)]
        else:
            pairs = [(a, float(r[link["target"]])) for a, r in zip(x, rows) if r[link["target"]] != ""]
        rho = spearman([p[0] for p in pairs], [p[1] for p in pairs])
        check(close(link["rho"], rho, 1e-9), f"Spearman {link['input']} ~ {link['target']}: {link['rho']} != {rho}")
    # Against the text, to the digits it prints.
    p = re.search(r"pass rate (\d+)/(\d+) = (\S+), Clopper-Pearson interval \[(\S+), (\S+)\]", text)
    check(p is not None, "no pass rate line in the text")
    if p:
        check((int(p[1]), int(p[2])) == (j["passed"], j["recorded"]), "pass counts differ from the text")
        for token, value in zip(p.groups()[2:], (j["pass_rate"][k] for k in ("estimate", "lower", "upper"))):
            check(abs(float(token.rstrip(",")) - value) <= 5e-5, f"pass rate {value} printed {token}")
    for req in j["requirements"]:
        line = re.search(re.escape(req["requirement"]) + r"\s+met (\d+)/(\d+): in at least (\S+)% .*\(interval \[(\S+), (\S+)\]\)", text)
        check(line is not None, f"no text line for {req['requirement']}")
        if line:
            check(int(line[1]) == req["met"] and abs(float(line[3]) - 100 * req["at_least"]) <= 5e-3, f"{req['requirement']}: text {line[0]}")
            check(abs(float(line[4].rstrip(",")) - req["rate"]["lower"]) <= 5e-5 and abs(float(line[5]) - req["rate"]["upper"]) <= 5e-5,
                  f"{req['requirement']}: interval {req['rate']} printed {line[4]} {line[5]}")
    needed = re.search(r"once N >= (\d+)", text)
    check(needed is not None and int(needed[1]) == j["failure_free_trials_for_99_percent"], "trials needed differ from the text")
    table = {}
    for line in text.splitlines():
        fields = line.replace("[", " ").replace("]", " ").replace(",", " ").split()
        if len(fields) == 9 and fields[0] in by_name:
            table[fields[0]] = [text_number(t) for t in fields[1:]]
    check(set(table) == set(by_name), f"the text's metric table has {sorted(table)}, the JSON {sorted(by_name)}")
    for name, printed in table.items():
        m = by_name[name]
        ours = [m["mean"]["estimate"], m["mean"]["sd"], m["mean"]["lower"], m["mean"]["upper"], m["median"]["estimate"],
                m["p95"]["estimate"], m["p95"]["lower"], m["p95"]["upper"]]
        for a, b in zip(ours, printed):
            check(close(a, b, 1e-4), f"{name}: JSON {ours}, text {printed}")
    shown = re.findall(r"^  ([+-]\d\.\d{3})  (.+) ~ (\S+)$", text, re.M)
    check(len(shown) == min(10, len(j["correlations"])), f"{len(shown)} correlations in the text")
    for (rho, inp, target), link in zip(shown, j["correlations"]):
        check(abs(float(rho) - link["rho"]) <= 5e-4 and inp == link["input"] and target == link["target"], f"correlation {link} printed {rho} {inp} {target}")
    return f"stats: {len(j['metrics'])} metrics, {len(j['correlations'])} correlations"


def zoh_gain(rate, h):
    return (1.0 - math.exp(-rate * h)) / h


def check_fit(json_path, text_path, csv_path, db_path):
    j = strict_json(json_path)
    text = open(text_path).read()
    rows = narrow_rows(csv_path)
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    check(j["trials"] == len(rows), f"trials {j['trials']}, the CSV has {len(rows)} rows")
    gains = {"end-effector position": ("planner.k_e_per_s", 0), "end-effector attitude": ("planner.k_e_per_s", 3),
             "base position": ("planner.k_0_per_s", 0), "base attitude": ("planner.k_0_per_s", 3)}
    inputs = {int(r["trial"]): json.loads(r["inputs"]) for r in rows}
    lines = 0
    for c in j["channels"]:
        name = c["channel"]
        row = re.search("^" + re.escape(name) + r"\s+(\d+)\s+(.*)$", text, re.M)
        check(row is not None, f"no text row for {name}")
        windows = re.search(re.escape(name) + r": decay window in (\d+) of (\d+) trials(?:; none in (.*))?$", text, re.M)
        check(windows is not None and int(windows[1]) == c["windows"], f"{name}: windows {c['windows']}, text {windows and windows[0]}")
        if windows and windows[3]:
            printed = {reason: int(n) for n, reason in (part.split(" ", 1) for part in windows[3].split(", "))}
            check(printed == c["no_window"], f"{name}: no_window {c['no_window']}, text {printed}")
        if c["kind"] == "no_windows":
            check(row is not None and "no decay windows" in row[2] and c["alpha"] is None, f"{name}: {c}")
            continue
        numbers = [float(t) for t in re.findall(r"[+-]?\d+\.\d+", row[2])] if row else []
        check(row is not None and int(row[1]) == c["trials"], f"{name}: trials {c['trials']}, text {row and row[0]}")
        a = c["alpha"]
        check(len(numbers) >= 3 and all(abs(x - y) <= 5e-5 for x, y in zip(numbers, (a["estimate"], a["lower"], a["upper"]))),
              f"{name}: alpha {a}, text {row and row[0]}")
        if c["kind"] != "line":
            continue
        lines += 1
        b = c["beta_per_s"]
        check(all(abs(x - y) <= 5e-5 for x, y in zip(numbers[3:6], (b["estimate"], b["lower"], b["upper"]))), f"{name}: beta {b}, text {row[0]}")
        stored = db.execute("SELECT alpha, alpha_lower, alpha_upper, beta FROM fits WHERE channel = ?", (name,)).fetchone()
        check(stored == (a["estimate"], a["lower"], a["upper"], b["estimate"]), f"{name}: JSON {a} {b}, table fits {stored}")
        # The line again, by least squares here: the stored rates as ZOH gains against the chosen gains.
        key, axis = gains[name]
        h = j["control_period_s"]
        points = [(inputs[t][key][axis], zoh_gain(k_hat, h))
                  for t, k_hat in db.execute("SELECT trial, k_hat FROM trial_rates WHERE channel = ?", (name,)) if k_hat * h < 1]
        check(len(points) == c["trials"], f"{name}: {len(points)} stored rates, JSON trials {c['trials']}")
        slope, intercept = statistics.linear_regression([p[0] for p in points], [p[1] for p in points])
        check(close(a["estimate"], slope, 1e-9) and abs(b["estimate"] - intercept) <= 1e-9 * max(1, abs(intercept)),
              f"{name}: alpha {a['estimate']}, beta {b['estimate']}; least squares here: {slope}, {intercept}")
    check(lines > 0, "no channel has a line fit: the campaign does not exercise the fit")
    return f"fit: {len(j['channels'])} channels, {lines} line fits"


def check_wide(wide_path, narrow_path):
    with open(wide_path, newline="") as f:
        table = list(csv.reader(f))
    header, body = table[0], table[1:]
    narrow = narrow_rows(narrow_path)
    check(len(body) == len(narrow), f"{len(body)} wide rows, {len(narrow)} narrow")
    for i, row in enumerate(body):
        check(len(row) == len(header), f"row {i} has {len(row)} cells, the header {len(header)}")
    check(len(set(header)) == len(header), "repeated column names")
    inputs = json.loads(narrow[0]["inputs"])
    spread = 0
    for c, title in enumerate(header):
        base = title.rsplit(" [", 1)[0]  # without its unit
        if title in narrow[0]:  # trial, outcome, detail, u, the text metrics: as the narrow export has them
            for w, n in zip(body, narrow):
                check(w[c] == n[title], f"{title}: {w[c]!r} != {n[title]!r}")
        elif base in narrow[0]:  # a metric with its unit
            check(title.endswith("]"), f"{title}: no unit")
            for w, n in zip(body, narrow):
                check(number(w[c]) == number(n[base]), f"{title}: {w[c]} != {n[base]}")
        else:  # an input component: PARAMETER[k] [unit] or PARAMETER [unit]
            name, k = base, None
            vector = re.match(r"^(.*)\[(\d+)\]$", name)
            if vector and vector[1] in inputs and isinstance(inputs[vector[1]], list):
                name, k = vector[1], int(vector[2])
            check(name in inputs, f"column {title!r} is neither a narrow column nor an input")
            if name not in inputs:
                continue
            spread += 1
            for w, n in zip(body, narrow):
                v = json.loads(n["inputs"])[name]
                v = v[k] if k is not None else v
                check(number(w[c]) == v, f"{title}: trial {w[0]}: {w[c]} != {v}")
    expected = sum(len(v) if isinstance(v, list) else 1 for v in inputs.values())
    check(spread == expected, f"{spread} input columns, the inputs have {expected} components")
    return f"wide: {len(header)} columns ({spread} input components), {len(body)} rows"


if __name__ == "__main__":
    what = {"stats": check_stats, "fit": check_fit, "wide": check_wide}[sys.argv[1]](*sys.argv[2:])
    for p in problems:
        print(p)
    print(f"{'FAILED' if problems else 'ok'}: {what}; {checked} checks, {len(problems)} failed")
    sys.exit(1 if problems else 0)
