#!/usr/bin/env python3
"""The numbers about the ensembles typed in README.md and docs/*.md, checked
against docs/data (issue 30, item 7).

tests/report/claims.txt lists them. A line `[PAGE]` starts the claims of PAGE
(a path from the repository's root); every other non-blank, non-comment line
is one claim:

    quoted text with each number in {braces}  =>  expression[, expression...]

The quoted text, braces removed, must occur in the page (runs of white space,
line breaks included, count as one space). Each expression is Python over the
functions below, which read docs/data only; its value, rounded to the decimals
the page typed, must be the typed number. So a claim fails when the page's
number is edited, when the text around it is reworded (the claim must follow),
and when the data no longer give it.

    python3 check_claims.py ROOT            check every claim; exit 1 on a failure
    python3 check_claims.py ROOT --mutate   check that each claim fails with its
                                            number changed (in the page and the claim
                                            alike), i.e. that no claim is vacuous
    python3 check_claims.py ROOT --update   after the data change (a rerun adopted):
                                            type each claim's numbers anew, in its page
                                            and in claims.txt, as the data give them, to
                                            the decimals and in the form typed before;
                                            print every change (read the prose around
                                            each: a number can outgrow its sentence),
                                            then check every claim; exit 1 on a failure

--update changes numbers only: a claim whose text is no longer in its page, or
whose expression fails, is reported and left for a person to fix.
"""
import csv
import math
import os
import re
import sys

ROOT = "."


# --- docs/data -----------------------------------------------------------

_cache = {}


def _csv(path):
    if path not in _cache:
        with open(os.path.join(ROOT, path), newline="") as f:
            _cache[path] = list(csv.DictReader(f))
    return _cache[path]


def _num(text):
    return float(text) if text not in ("", None) else math.nan


def _keys(path):
    out = {}
    with open(os.path.join(ROOT, path)) as f:
        for line in f:
            if "=" in line and not line.startswith("#"):
                k, v = line.split("=", 1)
                out[k.strip()] = v.strip()
    return out


def tr(ens, col):
    """docs/data/ENS/tables/transitions.csv, column COL."""
    return _num(_csv(f"docs/data/{ens}/tables/transitions.csv")[0][col])


def st(ens, col, rho):
    """docs/data/ENS/tables/stages.csv, column COL at the stage whose rho is RHO (± 0.005)."""
    for r in _csv(f"docs/data/{ens}/tables/stages.csv"):
        if abs(float(r["rho"]) - rho) < 0.005:
            return _num(r[col])
    raise ValueError(f"{ens}: no stage at rho {rho}")


def pooled_phi(ens, rho):
    """<k>/(<k2> - <k>) of the stage-mean moments."""
    z, k2 = st(ens, "Z", rho), st(ens, "k2", rho)
    return z / (k2 - z)


def jam_midpoint(ens):
    """Halfway between the last stage below rho_J and the first at or above it."""
    rows = sorted(float(r["rho"]) for r in _csv(f"docs/data/{ens}/tables/stages.csv"))
    j = tr(ens, "rho_J")
    k = next(i for i, x in enumerate(rows) if x >= j)
    return (rows[k - 1] + rows[k]) / 2


def first_z6(ens):
    """The first stage rho where the non-rattler Z reaches 6."""
    for r in _csv(f"docs/data/{ens}/tables/stages.csv"):
        if _num(r["Z"]) >= 6:
            return float(r["rho"])
    return math.nan


def _runs(ens):
    d = os.path.join(ROOT, "docs/data", ens)
    return sorted(os.path.join("docs/data", ens, n) for n in os.listdir(d) if n.startswith("run-"))


def _rho_max(ens):
    return float(_keys(f"docs/data/{ens}/ensemble.txt")["rho_max"])


def _complete(ens):
    top = _rho_max(ens)
    return [r for r in _runs(ens) if float(_csv(r + "/stages.csv")[-1]["target_rho"]) >= top - 1e-9]


def _steepest_rise(x, y):
    """topology::steepest_rise, written again: the midpoint of the steepest
    step, refined by the vertex of the parabola through its slope and its
    neighbours'."""
    mid = [(x[k] + x[k + 1]) / 2 for k in range(len(x) - 1)]
    slope = [(y[k + 1] - y[k]) / (x[k + 1] - x[k]) for k in range(len(x) - 1)]
    k = max(range(len(slope)), key=lambda i: (slope[i], -i))
    if k == 0 or k + 1 == len(slope):
        return mid[k]
    x0, x1, x2 = mid[k - 1 : k + 2]
    y0, y1, y2 = slope[k - 1 : k + 2]
    d01, d12 = (y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1)
    c = (d12 - d01) / (x2 - x0)
    if not c < 0:
        return x1
    return min(max((x0 + x1) / 2 - d01 / (2 * c), x0), x2)


def _rj_list(ens):
    out = []
    for r in _complete(ens):
        rows = _csv(r + "/stages.csv")
        out.append(_steepest_rise([float(a["rho"]) for a in rows], [float(a["Z"]) for a in rows]))
    return out


def _mean(v):
    return sum(v) / len(v)


def _se(v):
    """The standard error of the mean (NaN for fewer than two values)."""
    m = _mean(v)
    return math.sqrt(sum((a - m) ** 2 for a in v) / (len(v) - 1) / len(v)) if len(v) > 1 else math.nan


def rj(ens):
    """Mean over the complete realizations of each one's steepest rise of Z = 2C/N (the sensitivity table's ρ_J)."""
    return _mean(_rj_list(ens))


def rj_se(ens):
    return _se(_rj_list(ens))


def rj_diff_se(a, b):
    return math.hypot(rj_se(a), rj_se(b))


def complete(ens):
    return len(_complete(ens))


def runs(ens):
    return len(_runs(ens))


def stopped(ens):
    """The realizations whose progress.txt says failed."""
    return [r for r in _runs(ens) if _keys(r + "/progress.txt").get("state", "").startswith("failed")]


def stopped_last_rho(ens):
    """rho of the last completed stage of each stopped realization."""
    return [float(_csv(r + "/stages.csv")[-1]["rho"]) for r in stopped(ens)]


def stopped_progress_rho(ens):
    """progress.txt rho (the last report before the stop) of each stopped realization."""
    return [float(_keys(r + "/progress.txt")["rho"]) for r in stopped(ens)]


def wall_share(ens, rho):
    """Mean over realizations of wall contacts per particle at the stage RHO (run-rr/stages.csv)."""
    n = float(_keys(_runs(ens)[0] + "/run.txt")["count"])
    v = []
    for r in _runs(ens):
        for a in _csv(r + "/stages.csv"):
            if abs(float(a["rho"]) - rho) < 0.005:
                v.append(float(a["wall_contacts"]) / n)
    return sum(v) / len(v)


def dem_seconds(ens):
    """Each realization's DEM time: the sum of its run-rr/stages.csv wall_seconds."""
    return [sum(float(a["wall_seconds"]) for a in _csv(r + "/stages.csv")) for r in _runs(ens)]


def final_ke(ens):
    """Each realization's kinetic energy at its last stage (run-rr/stages.csv)."""
    return [float(_csv(r + "/stages.csv")[-1]["kinetic_energy"]) for r in _runs(ens)]


def median(v):
    v = sorted(v)
    return (v[(len(v) - 1) // 2] + v[len(v) // 2]) / 2


def cpu_h(ens):
    return tr(ens, "cpu_seconds") / 3600


def cpu_min_per_run(ens):
    return tr(ens, "cpu_seconds") / 60 / tr(ens, "realizations")


def _refined_list(ens):
    """The resolved realizations' refined rho_J: tables/refine.csv, or each
    run-rr/refine.csv where the ensemble has no tables (a banked one)."""
    table = f"docs/data/{ens}/tables/refine.csv"
    if os.path.exists(os.path.join(ROOT, table)):
        return [float(r["rho_J"]) for r in _csv(table) if r["refined"] == "1" and r["resolved"] == "1"]
    out = []
    for r in _runs(ens):
        path = r + "/refine.csv"
        if not os.path.exists(os.path.join(ROOT, path)):
            continue
        rows = _csv(path)
        if not rows:
            continue
        a = rows[0]
        if float(a["refined_hi"]) - float(a["refined_lo"]) < 1.5 * float(a["refine_step"]):
            out.append(float(a["rho_J"]))
    return out


def refined(ens):
    """Mean refined rho_J (to the sub-stage step) over the resolved realizations."""
    return _mean(_refined_list(ens))


def refined_se(ens):
    return _se(_refined_list(ens))


def refined_diff_se(a, b):
    return math.hypot(refined_se(a), refined_se(b))


def refined_n(ens):
    return len(_refined_list(ens))


def worker_cpu_s(ens):
    """run-rr/cpu.txt's CPU seconds of each realization whose every process was
    measured (a line "- WALL unmeasured" is a process killed before it was)."""
    v = []
    for r in _runs(ens):
        path = os.path.join(ROOT, r, "cpu.txt")
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            first = [line.split()[0] for line in f if line.strip() and not line.startswith("#")]
        if first and "-" not in first:
            v.append(sum(float(x) for x in first))
    return v


def worker_cpu_min(ens):
    """Mean over the realizations measured whole (worker_cpu_s) of the workers' CPU, refinement included, minutes."""
    v = worker_cpu_s(ens)
    return sum(v) / len(v) / 60


def worker_cpu_min_sum(*ens):
    """The sum of worker_cpu_min over several ensembles: one realization of each, minutes."""
    return sum(worker_cpu_min(e) for e in ens)


def worker_cpu_n(ens):
    """How many realizations of ENS have their workers' CPU measured whole."""
    return len(worker_cpu_s(ens))


FUNCS = {f.__name__: f for f in (tr, st, pooled_phi, jam_midpoint, first_z6, rj, rj_se, rj_diff_se, complete, runs, stopped,
                                 stopped_last_rho, stopped_progress_rho, wall_share, dem_seconds, final_ke, median, cpu_h,
                                 cpu_min_per_run, refined, refined_se, refined_diff_se, refined_n, worker_cpu_min, worker_cpu_min_sum, worker_cpu_s, worker_cpu_n)}
FUNCS.update(min=min, max=max, abs=abs, len=len, sum=sum)


# --- the claims ----------------------------------------------------------

CLAIMS = "tests/report/claims.txt"
NUMBER = re.compile(r"\{([^{}]*)\}")


def _bad(message):
    """Bad input (the claims file, a page): one line on stderr, exit code 2."""
    print(f"check_claims: {message}", file=sys.stderr)
    sys.exit(2)


def parse_claims(path, name):
    """The claims of file PATH, each with its place (NAME:LINE)."""
    if not os.path.isfile(path):
        _bad(f"{name}: no such file")
    claims, page = [], None
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            m = re.fullmatch(r"\[(.+)\]\s*", line)
            if m:
                page = m.group(1)
                continue
            if page is None or " => " not in line:
                _bad(f"{name}:{n}: expected [PAGE] or 'text => expression'")
            text, expr = line.split(" => ", 1)
            claims.append({"where": f"{name}:{n}", "page": page, "text": text.strip(), "expr": expr.strip()})
    return claims


def squash(s):
    return re.sub(r"\s+", " ", s)


def typed_value(s):
    return float(s.replace("−", "-").replace("+", ""))


def tolerance(s):
    """Half a unit of the last digit typed: 0.0005 for 0.033, 5e-10 for 4e-9."""
    mantissa, _, exponent = s.lower().partition("e")
    d = len(mantissa.split(".", 1)[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (-d + (int(exponent.replace("−", "-")) if exponent else 0))


def check(claim, pages):
    """None when the claim holds, else why not."""
    text = claim["text"]
    numbers = NUMBER.findall(text)
    if not numbers:
        return "no {number} in the quoted text"
    plain = squash(NUMBER.sub(lambda m: m.group(1), text))
    if plain not in pages[claim["page"]]:
        return f"not in {claim['page']}: \"{plain}\""
    try:
        values = eval(claim["expr"], dict(FUNCS, __builtins__={}))  # the claims file is ours, not user input
    except Exception as e:  # a missing file or column is a failed claim
        return f"cannot compute {claim['expr']}: {e}"
    if not isinstance(values, tuple):
        values = (values,)
    if len(values) != len(numbers):
        return f"{len(numbers)} numbers quoted, {len(values)} computed"
    for typed, v in zip(numbers, values):
        try:
            t, tol = typed_value(typed), tolerance(typed)
        except ValueError:
            return f"{{{typed}}} is not a number"
        if not (isinstance(v, (int, float)) and math.isfinite(v)) or abs(v - t) > tol * (1 + 1e-9):
            return f"typed {typed}, docs/data give {v!r} (allowed: ± {tol:g})"
    return None


def load_pages(claims):
    pages = {}
    for c in claims:
        if c["page"] not in pages:
            try:
                with open(os.path.join(ROOT, c["page"])) as f:
                    pages[c["page"]] = squash(f.read())
            except OSError as e:
                _bad(f"{c['where']}: page {c['page']}: {e.strerror}")
    return pages


def bump(number):
    """The typed number with its last digit changed by one (9 becomes 8)."""
    i = max(i for i, ch in enumerate(number) if ch.isdigit())
    digit = int(number[i])
    return number[:i] + str(digit - 1 if digit == 9 else digit + 1) + number[i + 1 :]


# --- --update ------------------------------------------------------------


def typed_like(typed, v):
    """V typed as TYPED was: the same decimals, exponent form and sign style.

    A typed sign (+, or the minus sign U+2212) marks a signed quantity: the new
    number gets + or −, and none when it rounds to zero. An unsigned number stays
    unsigned, with − when the value is negative."""
    sign_typed = typed[:1] in ("+", "−", "-")
    body = typed[1:] if sign_typed else typed
    mantissa, e, exponent = body.partition("e") if "e" in body else body.partition("E")
    d = len(mantissa.split(".", 1)[1]) if "." in mantissa else 0
    if e:
        m, x = f"{abs(v):.{d}e}".split("e")
        text, zero = f"{m}{e}{int(x)}", float(m) == 0
    else:
        text = f"{abs(v):.{d}f}"
        zero = float(text) == 0
    minus = "-" if typed[:1] == "-" else "−"
    if zero:
        return text
    if v < 0:
        return minus + text
    return "+" + text if sign_typed else text


def _text_pattern(text, old, new):
    """A regex for the claim's text in the raw page: any run of white space where
    the text has one, and each number a group, typed as before or anew (an
    earlier claim on the same words may have typed some of them already)."""
    parts = NUMBER.split(squash(text).strip())
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            out.append("(" + re.escape(old[i // 2]) + "|" + re.escape(new[i // 2]) + ")")
        else:
            out.append(r"\s+".join(re.escape(w) for w in part.split(" ")))
    return re.compile("".join(out))


def _write(path, text):
    """Whole or not at all: a temporary file beside PATH, renamed over it."""
    tmp = path + ".update.tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def update(claims, claims_path):
    """Type every claim's numbers anew from docs/data; returns the count of claims
    it could not update (text not in the page, or an expression that fails)."""
    raw = {}
    for c in claims:
        if c["page"] not in raw:
            with open(os.path.join(ROOT, c["page"])) as f:
                raw[c["page"]] = f.read()
    with open(claims_path) as f:
        claim_lines = f.read().split("\n")
    touched, stuck, changes = set(), 0, 0
    for c in claims:
        old = NUMBER.findall(c["text"])
        try:
            values = eval(c["expr"], dict(FUNCS, __builtins__={}))
        except Exception as e:
            print(f"{c['where']}: cannot compute {c['expr']}: {e} (left as it is)")
            stuck += 1
            continue
        if not isinstance(values, tuple):
            values = (values,)
        if len(values) != len(old) or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            print(f"{c['where']}: {len(old)} numbers quoted, computed {values!r} (left as it is)")
            stuck += 1
            continue
        try:
            new = [t if abs(v - typed_value(t)) <= tolerance(t) * (1 + 1e-9) else typed_like(t, v)
                   for t, v in zip(old, values)]
        except ValueError:
            print(f"{c['where']}: a {{braced}} text is not a number (left as it is)")
            stuck += 1
            continue
        if new == old:
            continue
        page = raw[c["page"]]
        matches = list(_text_pattern(c["text"], old, new).finditer(page))
        if not matches:
            print(f"{c['where']}: not in {c['page']}: \"{squash(NUMBER.sub(lambda m: m.group(1), c['text']))}\" (left as it is)")
            stuck += 1
            continue
        for m in reversed(matches):
            for g in range(len(old), 0, -1):
                page = page[: m.start(g)] + new[g - 1] + page[m.end(g):]
        raw[c["page"]] = page
        n = int(c["where"].rsplit(":", 1)[1]) - 1
        line, pos, out = claim_lines[n], 0, []
        text_end = line.index(" => ")
        for t, u in zip(old, new):
            i = line.index("{" + t + "}", pos)
            assert i < text_end
            out.append(line[pos:i] + "{" + u + "}")
            pos = i + len(t) + 2
        claim_lines[n] = "".join(out) + line[pos:]
        c["text"] = claim_lines[n].split(" => ", 1)[0].strip()
        touched.add(c["page"])
        for t, u in zip(old, new):
            if t != u:
                print(f"{c['page']}: {t} -> {u}  ({c['where']})")
                changes += 1
    for p in sorted(touched):
        _write(os.path.join(ROOT, p), raw[p])
    if touched:
        _write(claims_path, "\n".join(claim_lines))
    print(f"{changes} numbers typed anew on {len(touched)} pages, {stuck} claims left for a person")
    return stuck


def main(argv):
    global ROOT
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    ROOT = argv[1]
    claims_path = os.path.join(ROOT, CLAIMS)
    claims = parse_claims(claims_path, CLAIMS)
    pages = load_pages(claims)
    stuck = 0
    if "--update" in argv:
        stuck = update(claims, claims_path)
        claims = parse_claims(claims_path, CLAIMS)
        pages = load_pages(claims)
    if "--mutate" in argv:
        vacuous = 0
        for c in claims:
            first = NUMBER.search(c["text"])
            changed = "{" + bump(first.group(1)) + "}"
            mutated = dict(c, text=c["text"][: first.start()] + changed + c["text"][first.end() :])
            old_plain = squash(NUMBER.sub(lambda m: m.group(1), c["text"]))
            new_plain = squash(NUMBER.sub(lambda m: m.group(1), mutated["text"]))
            edited = dict(pages)
            edited[c["page"]] = pages[c["page"]].replace(old_plain, new_plain)
            # The number changed in the page alone, and in the page and the claim together.
            if check(c, edited) is None or check(mutated, edited) is None:
                print(f"{c['where']}: still holds with {first.group(1)} changed to {changed[1:-1]}")
                vacuous += 1
        print(f"{len(claims)} claims, {vacuous} that a changed number does not break")
        return 1 if vacuous else 0
    failed = 0
    for c in claims:
        why = check(c, pages)
        if why:
            print(f"{c['where']}: {c['page']}: {why}")
            failed += 1
    print(f"{len(claims)} claims on {len(pages)} pages, {failed} failed")
    return 1 if failed or stuck else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
