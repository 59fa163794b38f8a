"""The Markdown report: each claim of the paper (SPEC §7) beside what our runs measured.

A claim is checked with paired comparisons: the cells of an experiment share their seeds,
so seed ``k`` gives both cells the same initial batteries, and the difference per seed is
tested with the two-sided Wilcoxon signed-rank test (``alpha = 0.05``). A trend over the
scales is tested with Spearman's rank correlation over every trial. Verdicts are computed;
the explanations of why a claim fails are the model's (``docs/model.md``), chosen by what
the numbers show.
"""

from __future__ import annotations

import dataclasses
import datetime
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .metrics import METRICS
from .results import FIGURES_DIR, Results, Stat, stat

ALPHA = 0.05
REPORT = "report.md"

SUPPORTED = "supported"
PARTLY = "partly supported"
NOT_SUPPORTED = "not supported"
CONTRADICTED = "contradicted"
NOT_MEASURED = "not measured"

# The paper's Table II (energy consumed per robot, battery %): style, law, conflict handling.
PAPER_TABLE_II: tuple[tuple[str, str, bool, float, float, float], ...] = (
    ("1+1+1", "High_E", True, 69.42, 55.52, 64.18),
    ("1+1+1", "Low_E", True, 63.09, 45.70, 56.00),
    ("1+1+1", "T+High_E", True, 70.04, 56.75, 63.24),
    ("1+1+1", "T+Low_E", True, 63.25, 49.18, 56.62),
    ("1+2", "T+Low_E", True, 45.97, 31.78, 39.60),
    ("2+1", "T+Low_E", True, 44.69, 31.66, 39.07),
    ("1+1+1", "T+Low_E", False, 49.88, 29.48, 41.20),
    ("1+2", "T+Low_E", False, 32.70, 23.14, 28.50),
    ("2+1", "T+Low_E", False, 38.53, 24.72, 30.36),
)


@dataclasses.dataclass(frozen=True)
class Comparison:
    """``lower`` was claimed to give a lower ``metric`` than ``higher``."""

    experiment: str
    metric: str
    lower: str
    higher: str
    a: Stat
    b: Stat
    pairs: int
    wins: int
    ties: int
    p: float | None

    @property
    def verdict(self) -> str:
        if self.pairs == 0:
            return NOT_MEASURED
        if self.ties == self.pairs:
            return "identical"
        direction = self.a.mean < self.b.mean
        significant = self.p is not None and self.p < ALPHA
        if direction and significant:
            return SUPPORTED
        if not direction and significant:
            return CONTRADICTED
        return "no significant difference"

    def line(self) -> str:
        p = "n/a" if self.p is None else f"{self.p:.3g}"
        return (
            f"{self.lower} {self.a} vs {self.higher} {self.b}: lower in {self.wins}/"
            f"{self.pairs} seeds, equal in {self.ties}, Wilcoxon p = {p} → **{self.verdict}**"
        )


def _wilcoxon(diffs: list[float]) -> float | None:
    """``scipy.stats.wilcoxon(nonzero).pvalue``, the tied small samples made fast.

    With ties and at most 13 pairs scipy runs an exact permutation test over the 2**n sign
    flips, but evaluates its statistic flip by flip (a second per test). The same test
    with the statistic evaluated for every flip at once gives the same p-value (the
    statistic is a sum of half-integer ranks, exact in floating point)."""
    nonzero = [d for d in diffs if d != 0]
    if not nonzero:
        return None
    from scipy import stats

    if len(nonzero) <= _EXACT_PAIRS and len({abs(d) for d in nonzero}) < len(nonzero):
        test = stats.permutation_test(
            (nonzero,),
            _signed_rank_sum,
            permutation_type="samples",
            vectorized=True,
            alternative="two-sided",
            axis=-1,
        )
        return float(test.pvalue)
    return float(stats.wilcoxon(nonzero).pvalue)


_EXACT_PAIRS = 13
"""scipy's limit for the exact permutation test of tied samples (2**13 < 9999 resamples)."""


def _signed_rank_sum(d: Any, axis: int = -1) -> Any:
    """The sum of the ranks of ``|d|`` where ``d > 0`` (Wilcoxon's R+), along ``axis``."""
    import numpy as np
    from scipy.stats import rankdata

    d = np.asarray(d, dtype=float)
    return np.sum((d > 0) * rankdata(np.abs(d), axis=axis), axis=axis)


IMPROVED_ROUTING = "priority-stop-go"
VARIANTS = ("faithful", "improved")
"""The paper's system (the paper scenarios' defaults: ``paper-stop-go``) and our improved
routing planner (``priority-stop-go``), compared claim by claim on the same seeds."""


def variant_of(axes: dict[str, Any]) -> str:
    """``improved`` for a cell that swaps in our detouring planner, else ``faithful``."""
    return "improved" if axes.get("routing") == IMPROVED_ROUTING else "faithful"


def find_cell(
    res: Results, experiment: str, axes: dict[str, Any], variant: str | None = None
) -> dict[str, Any] | None:
    """The first cell whose axes include ``axes`` (and of ``variant``, if given)."""
    if variant is None:
        return res.find_cell(experiment, axes)
    exp = res.experiments.get(experiment)
    if exp is None:
        return None
    for c in exp["cells"]:
        ax = c["axes"]
        if variant_of(ax) == variant and all(ax.get(k) == v for k, v in axes.items()):
            return dict(c)
    return None


def compare(
    res: Results,
    experiment: str,
    lower: dict[str, Any],
    higher: dict[str, Any],
    metric: str,
    variant: str | None = None,
) -> Comparison | None:
    a_cell = find_cell(res, experiment, lower, variant)
    b_cell = find_cell(res, experiment, higher, variant)
    if a_cell is None or b_cell is None:
        return None
    a = res.by_seed(experiment, a_cell["index"], metric)
    b = res.by_seed(experiment, b_cell["index"], metric)
    seeds = sorted(set(a) & set(b))
    diffs = [a[s] - b[s] for s in seeds]
    return Comparison(
        experiment=experiment,
        metric=metric,
        lower=a_cell["label"],
        higher=b_cell["label"],
        a=stat([a[s] for s in seeds]),
        b=stat([b[s] for s in seeds]),
        pairs=len(seeds),
        wins=sum(1 for d in diffs if d < 0),
        ties=sum(1 for d in diffs if d == 0),
        p=_wilcoxon(diffs),
    )


def by_variant(verdicts: dict[str, list[str]]) -> str:
    """One verdict per variant that was measured: ``faithful: …; improved: …``."""
    parts = [f"{v}: {overall(verdicts[v])}" for v in VARIANTS if verdicts.get(v)]
    return "; ".join(parts) if parts else NOT_MEASURED


def overall(verdicts: Sequence[str]) -> str:
    measured = [v for v in verdicts if v != NOT_MEASURED]
    if not measured:
        return NOT_MEASURED
    if all(v == SUPPORTED for v in measured):
        return SUPPORTED
    if any(v == SUPPORTED for v in measured):
        return PARTLY
    if any(v == CONTRADICTED for v in measured):
        return CONTRADICTED
    return NOT_SUPPORTED


@dataclasses.dataclass
class Claim:
    key: str
    text: str
    source: str
    measured: str = ""
    verdict: str = NOT_MEASURED
    details: list[str] = dataclasses.field(default_factory=list)
    why: list[str] = dataclasses.field(default_factory=list)


# ----------------------------------------------------------------------------- the claims

LOW_LAWS = (
    ("Low_E", "High_E"),
    ("T+Low_E", "T+High_E"),
    ("T+Low_E", "Low_E"),
    ("T+Low_E", "High_E"),
)
"""Claimed lower first: the low-energy laws against the high ones, T+Low_E against the rest."""
KEY_METRICS = ("conflicts.paper", "conflicts.total", "energy.total")


def _pure_law(
    res: Results, experiment: str, law: str, variant: str = "faithful"
) -> dict[str, Any] | None:
    """The cell of ``law`` with the paper's formation planner (not CATA_U) and conflict
    handling, of ``variant``."""
    exp = res.experiments.get(experiment)
    if exp is None:
        return None
    for c in exp["cells"]:
        ax = c["axes"]
        if (
            variant_of(ax) == variant
            and ax.get("law") == law
            and ax.get("formation", "distance-matrix") == "distance-matrix"
            and ax.get("conflict_handling", True) is True
            and Path(str(ax.get("scenario", ""))).stem in ("", "dynamic-1-1-1")
        ):
            return dict(ax)
    return None


def claim_laws(res: Results) -> Claim:
    claim = Claim(
        "laws",
        "T+Low_E and Low_E give fewer conflicts and less energy than the High_E laws",
        "paper §Impact of priority laws (batteries N(90, 30)); also §Static (T+Low_E best) "
        "and Table II (1+1+1)",
    )
    verdicts: dict[str, list[str]] = {v: [] for v in VARIANTS}
    summary: list[str] = []
    for exp, metrics in (
        ("laws", KEY_METRICS),
        ("static", KEY_METRICS),
        ("dynamic", ("consumed.mean", "conflicts.paper", "conflicts.total")),
    ):
        if exp not in res.experiments:
            continue
        for variant in VARIANTS:
            for metric in metrics:
                for low, high in LOW_LAWS:
                    a = _pure_law(res, exp, low, variant)
                    b = _pure_law(res, exp, high, variant)
                    if a is None or b is None:
                        continue
                    c = compare(res, exp, a, b, metric, variant)
                    if c is None or c.pairs == 0:
                        continue
                    claim.details.append(f"[{variant}] {exp}, {metric}: {c.line()}")
                    verdicts[variant].append(c.verdict)
                    if variant == "faithful" and metric in ("conflicts.paper", "energy.total"):
                        summary.append(
                            f"{exp} {metric} {low} {c.a.mean:.4g} vs {high} {c.b.mean:.4g}"
                        )
    claim.verdict = by_variant(verdicts)
    claim.measured = "; ".join(summary[:4]) + (" …" if len(summary) > 4 else "")
    for exp in ("laws", "static"):
        why = _laws_why(res, exp)
        if why:
            claim.why.append(why)
    return claim


STAGES = (
    ("conflicts.selection", "selection disagreements"),
    ("conflicts.formation", "formation disagreements"),
    ("conflicts.formation_contested", "contested formation vertices"),
    ("conflicts.routing", "routing disagreements"),
    ("conflicts.routing_pairs", "potential collisions"),
)


def _mean(res: Results, experiment: str, axes: dict[str, Any] | None, metric: str) -> float | None:
    if axes is None:
        return None
    cell = res.find_cell(experiment, axes)
    if cell is None:
        return None
    s = res.stat(experiment, cell["index"], metric)
    return s.mean if s.n else None


def _pair_mean(res: Results, experiment: str, laws: Sequence[str], metric: str) -> float | None:
    values = [_mean(res, experiment, _pure_law(res, experiment, law), metric) for law in laws]
    known = [v for v in values if v is not None]
    return sum(known) / len(known) if len(known) == len(values) else None


def _laws_why(res: Results, experiment: str) -> str:
    """Where the laws' numbers differ: which conflict stage, how much energy and distance."""
    if experiment not in res.experiments:
        return ""
    low_laws, high_laws = ("Low_E", "T+Low_E"), ("High_E", "T+High_E")
    parts = []
    for metric, name in STAGES:
        lo, hi = (_pair_mean(res, experiment, laws, metric) for laws in (low_laws, high_laws))
        if lo is not None and hi is not None:
            parts.append((hi - lo, name, lo, hi))
    if not parts:
        return ""
    parts.sort(key=lambda p: -abs(p[0]))
    _, name, lo, hi = parts[0]
    text = (
        f"In '{experiment}', the conflict stage where the low- and high-energy laws differ most "
        f"is {name}: {lo:.1f} per run with Low_E/T+Low_E against {hi:.1f} with "
        "High_E/T+High_E (mean of the two laws)."
    )
    e_lo, e_hi = (
        _pair_mean(res, experiment, laws, "energy.total") for laws in (low_laws, high_laws)
    )
    d_lo, d_hi = (
        _pair_mean(res, experiment, laws, "distance.total") for laws in (low_laws, high_laws)
    )
    books = {
        name: _pair_mean(res, experiment, low_laws + high_laws, f"energy.{name}")
        for name in ("moving", "held", "performing", "idle", "communication")
    }
    if e_lo and e_hi and d_lo and d_hi and all(v is not None for v in books.values()):
        whole = (e_lo + e_hi) / 2
        shares = ", ".join(f"{name} {100 * (v or 0.0) / whole:.0f} %" for name, v in books.items())
        text += (
            f" Energy differs by {100 * (e_hi - e_lo) / e_lo:+.1f} % and distance by "
            f"{100 * (d_hi - d_lo) / d_lo:+.1f} % (high against low); the energy goes to "
            f"{shares} (mean of the four laws)."
        )
    return text


def claim_cata(res: Results) -> Claim:
    claim = Claim(
        "cata",
        "the distance matrix beats CATA_U on conflicts and energy",
        "paper §Static (Low_E vs CATA_U) and §Impact of priority laws (task orders)",
    )
    verdicts: dict[str, list[str]] = {v: [] for v in VARIANTS}
    same_trace = 0
    pairs = 0
    summary: list[str] = []
    comparisons: list[tuple[str, str, dict[str, Any], dict[str, Any]]] = []
    for variant in VARIANTS:
        for exp in ("static", "laws"):
            if exp in res.experiments:
                comparisons.append(
                    (
                        exp,
                        variant,
                        {"law": "Low_E", "formation": "distance-matrix"},
                        {"formation": "cata-u"},
                    )
                )
        if "task-order" in res.experiments:
            for c in res.experiments["task-order"]["cells"]:
                if c["axes"].get("formation") == "cata-u" and variant_of(c["axes"]) == variant:
                    order = c["axes"].get("task_order")
                    comparisons.append(
                        (
                            "task-order",
                            variant,
                            {"task_order": order, "formation": "distance-matrix"},
                            {"task_order": order, "formation": "cata-u"},
                        )
                    )
    for exp, variant, ours, theirs in comparisons:
        if find_cell(res, exp, ours, variant) is None:
            ours = {k: v for k, v in ours.items() if k != "formation"}
        for metric in KEY_METRICS:
            c = compare(res, exp, ours, theirs, metric, variant)
            if c is None or c.pairs == 0:
                continue
            claim.details.append(f"[{variant}] {exp}, {metric}: {c.line()}")
            verdicts[variant].append(c.verdict)
            if metric == "conflicts.paper" and variant == "faithful":
                summary.append(f"{exp} {c.lower} {c.a.mean:.4g} vs {c.higher} {c.b.mean:.4g}")
        cmp_trace = compare(res, exp, ours, theirs, "ticks", variant)
        if cmp_trace is not None:
            a_cell = find_cell(res, exp, ours, variant)
            b_cell = find_cell(res, exp, theirs, variant)
            assert a_cell is not None and b_cell is not None
            sa = _digests(res, exp, a_cell["index"])
            sb = _digests(res, exp, b_cell["index"])
            common = set(sa) & set(sb)
            pairs += len(common)
            same_trace += sum(1 for s in common if sa[s] == sb[s])
    claim.verdict = by_variant(verdicts)
    claim.measured = (
        "conflicts (paper's measure): "
        + "; ".join(summary[:3])
        + (" …" if len(summary) > 3 else "")
    )
    if pairs:
        claim.measured += f"; identical runs (same trace digest) in {same_trace}/{pairs} pairs"
    if pairs and same_trace:
        claim.why.append(
            f"In {same_trace} of {pairs} paired trials CATA_U and the distance matrix produced "
            "the very same run (equal trace digests). CATA_U's reward b = V·exp(−d/L) falls "
            "strictly with distance, so its argmax is the distance matrix's argmin; the two "
            "differ only where the collision-cone penalty (w = 0.5) changes a robot's "
            "choice. Both run through the same negotiation (the paper fed CATA_U's utility "
            "matrix into SASS the same way), so where a penalty does change a choice the "
            "conflicts that follow go either way: there is no systematic winner."
        )
    if not claim.verdict.startswith(f"faithful: {SUPPORTED}") and any(verdicts.values()):
        claim.why.append(
            "The paper's explanation (CATA_U resolves conflicts only at routing) does not "
            "apply to our CATA_U: it is a formation planner inside the same negotiation, so "
            "both variants share the selection, the agreement and the routing."
        )
    return claim


def _digests(res: Results, experiment: str, cell: int) -> dict[int, str]:
    return {
        int(r["seed"]): str(r.get("trace_sha256"))
        for r in res.rows_of(experiment, cell)
        if r.get("trace_sha256")
    }


def claim_scale(res: Results) -> Claim:
    claim = Claim(
        "scale",
        "conflicts and the share of communication energy rise with scale",
        "paper §Scalability and complexity (R5+T1 … R20+T4)",
    )
    exp = res.experiments.get("scale")
    if exp is None:
        return claim
    from scipy.stats import spearmanr

    verdicts: dict[str, list[str]] = {v: [] for v in VARIANTS}
    parts = []
    tested = ("conflicts.paper", "energy.communication_share")
    for variant in VARIANTS:
        cells = [c for c in exp["cells"] if variant_of(c["axes"]) == variant]
        for metric in (
            "conflicts.paper",
            "energy.communication_share",
            "conflicts.total",
            "energy.communication_per_task",
        ):
            xs: list[float] = []
            ys: list[float] = []
            means = []
            for k, c in enumerate(cells):
                vals = res.values("scale", c["index"], metric)
                xs.extend([float(k)] * len(vals))
                ys.extend(vals)
                means.append(f"{c['label']} {stat(vals)}")
            if len(set(ys)) < 2:
                continue
            rho, p = spearmanr(xs, ys)
            rho, p = float(rho), float(p)
            if metric in tested:
                verdicts[variant].append(
                    SUPPORTED
                    if rho > 0 and p < ALPHA
                    else CONTRADICTED
                    if rho < 0 and p < ALPHA
                    else "no significant trend"
                )
                parts.append(f"[{variant}] {metric} ρ = {rho:+.2f}")
            claim.details.append(
                f"[{variant}] {metric}: {'; '.join(means)} — Spearman ρ = {rho:+.2f}, "
                f"p = {p:.3g}" + ("" if metric in tested else " (context)")
            )
    claim.verdict = by_variant(verdicts)
    claim.measured = ", ".join(parts)
    if not claim.verdict.startswith(f"faithful: {SUPPORTED};") and any(verdicts.values()):
        per_robot = []
        for c in exp["cells"]:
            if variant_of(c["axes"]) != "faithful":
                continue
            conflicts = _mean(res, "scale", c["axes"], "conflicts.paper")
            robots = _robots(res, "scale", c["axes"])
            if conflicts is not None and robots:
                per_robot.append(f"{c['label']} {conflicts / robots:.1f}")
        have, _ = _rounds_per_tick(res, "scale")
        claim.why.append(
            "The four scales are four layouts from the authors' files (their own start "
            "positions and tasks), not one layout grown, so conflicts follow the geometry "
            "as much as the count; per robot they are "
            + (", ".join(per_robot) or "n/a")
            + ". In a fully connected graph a DCM exchange reaches equilibrium in the same "
            "number of rounds whatever the fleet size, and each round costs each robot "
            "0.01 %, so the communication share depends on how often robots renegotiate, "
            "not on how many they are"
            + (f" (here {have:.2f} rounds per robot per tick)." if have is not None else ".")
        )
    return claim


def claim_third(res: Results) -> Claim:
    claim = Claim(
        "third",
        "negotiation costs about a third of the energy in the static case",
        "paper §Static (Fig. energy with and without negotiation cost)",
    )
    exp = res.experiments.get("static")
    if exp is None:
        return claim
    shares: dict[str, list[float]] = {v: [] for v in VARIANTS}
    for c in exp["cells"]:
        s = res.stat("static", c["index"], "energy.communication_share")
        if not s.n:
            continue
        variant = variant_of(c["axes"])
        shares[variant].append(s.mean)
        claim.details.append(f"[{variant}] {c['label']}: communication share {s}")
    if not any(shares.values()):
        return claim
    verdicts: dict[str, list[str]] = {v: [] for v in VARIANTS}
    measured = []
    for variant, values in shares.items():
        if not values:
            continue
        mean = sum(values) / len(values)
        measured.append(f"{variant} {100 * mean:.1f} %")
        verdicts[variant].append(SUPPORTED if 0.25 <= mean <= 0.42 else NOT_SUPPORTED)
    claim.measured = "communication share of the energy consumed (mean over cells): " + ", ".join(
        measured
    )
    claim.verdict = by_variant(verdicts)
    have, need = _rounds_per_tick(res, "static")
    if NOT_SUPPORTED in claim.verdict and have is not None and need is not None:
        claim.why.append(
            "We charge 0.01 % per exchange (a DCM round) per participating robot and count "
            f"them exactly (SPEC §2). A robot took part in {have:.2f} exchanges per tick on "
            "average over the cells; for communication to cost half as much as moving and "
            f"standing together (a third of the total) it would take {need:.1f}. The "
            "faithful variant makes the authors' exchanges every routing round (3 for every "
            "robot, 5 more in a conflict set, seated robots included); the improved planner "
            "exchanges proposals only within collision reach and seated robots fall silent."
        )
    return claim


def _rounds_per_tick(res: Results, experiment: str) -> tuple[float | None, float | None]:
    """Rounds a robot took part in per tick, and the rounds that would make comm a third."""
    have, need = [], []
    for r in res.rows_of(experiment):
        try:
            total, comm = float(r["energy.total"]), float(r["energy.communication"])
            per_robot, rounds = float(r["consumed.mean"]), float(r["comm.robot_rounds"])
            ticks = float(r["ticks"])
        except (KeyError, TypeError, ValueError):
            continue
        if per_robot <= 0 or rounds <= 0 or ticks <= 0:
            continue
        robots = total / per_robot
        have.append(rounds / (robots * ticks))
        need.append(0.5 * (total - comm) / (robots * ticks) / (comm / rounds))
    if not have:
        return None, None
    return sum(have) / len(have), sum(need) / len(need)


def claim_dynamic(res: Results) -> Claim:
    claim = Claim(
        "dynamic",
        "handling conflicts costs energy in dynamic task assignment (Table II: more battery "
        "consumed with conflict handling than without)",
        "paper §Dynamic multi-task assignments, Table II and Fig. total battery level",
    )
    exp = res.experiments.get("dynamic")
    if exp is None:
        return claim
    verdicts = []
    parts = []
    notes: list[str] = []
    for style in ("dynamic-1-1-1", "dynamic-1-2", "dynamic-2-1"):
        with_c = _find_style(res, style, "T+Low_E", True)
        without = _find_style(res, style, "T+Low_E", False)
        if with_c is None or without is None:
            continue
        c = compare(res, "dynamic", without, with_c, "consumed.mean")
        if c is None or c.pairs == 0:
            continue
        claim.details.append(f"{_style(style)}, consumed.mean: {c.line()}")
        verdicts.append(c.verdict)
        parts.append(f"{_style(style)} {c.b.mean:.1f} with vs {c.a.mean:.1f} without")
        e = compare(res, "dynamic", without, with_c, "energy.communication")
        if e is not None and e.pairs:
            claim.details.append(f"{_style(style)}, energy.communication: {e.line()}")
            robots = _robots(res, "dynamic", with_c)
            if robots:
                notes.append(
                    f"{_style(style)}: conflict handling cost {(e.b.mean - e.a.mean) / robots:.2f}"
                    f" % of battery per robot in communication; consumption per robot differs "
                    f"by {c.b.mean - c.a.mean:+.2f} %"
                )
        unfinished = _unfinished(res, "dynamic", with_c) + _unfinished(res, "dynamic", without)
        if unfinished:
            notes.append(f"{_style(style)}: {unfinished}")
    claim.verdict = overall(verdicts)
    claim.measured = "consumed per robot (mean): " + "; ".join(parts)
    gaps = _paper_gaps(res)
    if gaps:
        notes.append("the gap with against without conflict handling, paper vs ours: " + gaps)
    if notes:
        claim.why.append("; ".join(notes) + ".")
    if claim.verdict != SUPPORTED and verdicts:
        claim.why.append(
            "Without conflict handling our robots skip only the routing negotiation (no "
            "route exchange; they yield by a fixed convention and the safety guard): they "
            "still negotiate selection and formation, and communication is a small share of "
            "the energy (see the one-third claim), so removing it saves little. The paper's "
            "gap (e.g. 39.6 against 28.5 % for 1+2) is of the size of its communication "
            "energy, which our model does not reproduce."
        )
    return claim


def _paper_gaps(res: Results) -> str:
    paper = {(st, law, c): mean for st, law, c, _, _, mean in PAPER_TABLE_II}
    out = []
    for style in ("1+1+1", "1+2", "2+1"):
        stem = "dynamic-" + style.replace("+", "-")
        ours = [
            _mean(res, "dynamic", _find_style(res, stem, "T+Low_E", c), "consumed.mean")
            for c in (True, False)
        ]
        if ours[0] is None or ours[1] is None:
            continue
        theirs = paper[(style, "T+Low_E", True)] - paper[(style, "T+Low_E", False)]
        out.append(f"{style} {theirs:+.1f} vs {ours[0] - ours[1]:+.1f} points")
    return ", ".join(out)


def _robots(res: Results, experiment: str, axes: dict[str, Any]) -> float | None:
    total = _mean(res, experiment, axes, "energy.total")
    per_robot = _mean(res, experiment, axes, "consumed.mean")
    if not total or not per_robot:
        return None
    return round(total / per_robot)


def _unfinished(res: Results, experiment: str, axes: dict[str, Any]) -> str:
    cell = res.find_cell(experiment, axes)
    if cell is None:
        return ""
    counts = res.status_counts(experiment, cell["index"])
    bad = {k: v for k, v in counts.items() if k != "completed"}
    if not bad:
        return ""
    shown = ", ".join(f"{v} {k}" for k, v in sorted(bad.items()))
    return f"{shown} of {sum(counts.values())} runs of '{cell['label']}' did not complete"


def _style(stem: str) -> str:
    return stem.removeprefix("dynamic-").replace("-", "+")


def _find_style(res: Results, stem: str, law: str, conflict: bool) -> dict[str, Any] | None:
    exp = res.experiments.get("dynamic")
    if exp is None:
        return None
    for c in exp["cells"]:
        ax = c["axes"]
        if (
            Path(str(ax.get("scenario", ""))).stem == stem
            and ax.get("law") == law
            and ax.get("conflict_handling", True) is conflict
        ):
            return dict(ax)
    return None


CLAIMS: tuple[Callable[[Results], Claim], ...] = (
    claim_laws,
    claim_cata,
    claim_scale,
    claim_third,
    claim_dynamic,
)


# ----------------------------------------------------------------------------- writing


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def _table_ii(res: Results) -> list[str]:
    lines = [
        "## Table II: energy consumed per robot in dynamic task assignment",
        "",
        'The paper captions it "energy level", but the authors\' data show the figures are '
        "the energy *consumed* per robot over the run (SPEC §7); ours are the same measure, "
        "battery % consumed per robot, mean ± std over trials of the run's max, min and mean "
        "over robots.",
        "",
    ]
    rows = []
    for style, law, conflict, mx, mn, mean in PAPER_TABLE_II:
        stem = "dynamic-" + style.replace("+", "-")
        axes = _find_style(res, stem, law, conflict)
        cell = res.find_cell("dynamic", axes) if axes else None
        if cell is None:
            ours = ["not run"] * 3
            runs = ""
        else:
            ours = [
                str(res.stat("dynamic", cell["index"], m))
                for m in ("consumed.max", "consumed.min", "consumed.mean")
            ]
            counts = res.status_counts("dynamic", cell["index"])
            runs = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
        rows.append(
            [
                style,
                law,
                "✓" if conflict else "–",
                f"{mx:.2f}",
                f"{mn:.2f}",
                f"{mean:.2f}",
                *ours,
                runs,
            ]
        )
    lines += _table(
        [
            "tasks",
            "priority",
            "conflict",
            "paper max",
            "paper min",
            "paper mean",
            "ours max",
            "ours min",
            "ours mean",
            "our runs",
        ],
        rows,
    )
    close: list[str] = []
    far: list[str] = []
    for style, law, conflict, _, _, mean in PAPER_TABLE_II:
        axes = _find_style(res, "dynamic-" + style.replace("+", "-"), law, conflict)
        our_mean = _mean(res, "dynamic", axes, "consumed.mean")
        if our_mean is None:
            continue
        name = f"{style} {law} {'with' if conflict else 'without'} ({our_mean - mean:+.1f})"
        (close if abs(our_mean - mean) <= 3.0 else far).append(name)
    if close or far:
        lines += [
            "",
            "Our mean consumption per robot minus the paper's: within 3 points for "
            + (", ".join(close) or "no row")
            + "; further for "
            + (", ".join(far) or "no row")
            + ".",
        ]
    lines += _law_order(res)
    return lines


def _law_order(res: Results) -> list[str]:
    """Do our runs rank the laws as the authors' Table II does (1+1+1, with conflicts)?"""
    paper: dict[str, float] = {}
    ours: dict[str, float] = {}
    for style, law, conflict, _, _, mean in PAPER_TABLE_II:
        if style != "1+1+1" or not conflict:
            continue
        our_mean = _mean(
            res, "dynamic", _find_style(res, "dynamic-1-1-1", law, True), "consumed.mean"
        )
        if our_mean is not None:
            paper[law], ours[law] = mean, our_mean
    if len(paper) < 3:
        return []
    from scipy.stats import kendalltau

    laws = sorted(paper)
    tau = float(kendalltau([paper[k] for k in laws], [ours[k] for k in laws]).statistic)

    def order(values: dict[str, float]) -> str:
        return " < ".join(sorted(values, key=lambda k: (values[k], k)))

    return [
        "",
        "Order of the laws by mean consumption per robot (1+1+1, with conflict handling): "
        f"paper {order(paper)}; ours {order(ours)}; Kendall τ = {tau:+.2f} "
        f"over {len(laws)} laws (+1: the same order, −1: reversed).",
    ]


def _experiment_tables(res: Results) -> list[str]:
    lines = ["## Measured, per experiment", ""]
    shown = (
        "conflicts.paper",
        "conflicts.total",
        "energy.total",
        "energy.moving",
        "energy.held",
        "energy.performing",
        "energy.communication",
        "energy.communication_share",
        "distance.total",
        "consumed.mean",
    )
    for exp in res.suite["experiments"]:
        if not res.rows_of(exp["name"]):
            continue
        metrics = [m for m in shown if m in exp["metrics"]]
        lines += [f"### {exp['name']}: {exp['description']}", ""]
        rows = []
        for c in exp["cells"]:
            counts = res.status_counts(exp["name"], c["index"])
            rows.append(
                [
                    c["label"],
                    *(str(res.stat(exp["name"], c["index"], m)) for m in metrics),
                    ", ".join(f"{v} {k}" for k, v in sorted(counts.items())),
                ]
            )
        lines += _table(["cell", *metrics, "runs"], rows)
        figs = [
            f"![{exp['name']} {f['name']}]({FIGURES_DIR}/{exp['name']}-{f['name']}.png)"
            for f in exp["figures"]
        ]
        if figs:
            lines += ["", *figs]
        lines.append("")
    return lines


def render(res: Results) -> str:
    claims = [evaluate(res) for evaluate in CLAIMS]
    total = sum(len(e["cells"]) * len(e["seeds"]) for e in res.suite["experiments"])
    distinct = len({r["trial_id"] for r in res.rows})
    statuses: dict[str, int] = {}
    for r in res.rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    lines = [
        f"# {res.suite['name']}: the paper's claims against our runs",
        "",
        f"Experiment file `{_rel(res.suite['path'])}`; {len(res.rows)} of {total} trials "
        f"recorded ({', '.join(f'{v} {k}' for k, v in sorted(statuses.items()))}"
        + (
            f"; {distinct} distinct simulations: a trial that two experiments share is run "
            "once and shown in both"
            if distinct < len(res.rows)
            else ""
        )
        + "). "
        "Every number is mean ± sample standard deviation over the trials (seeds); cells "
        "of one experiment share their seeds, so seed k gives every cell the same initial "
        "batteries.",
        "",
    ]
    if res.runs:
        lines += ["Runs into this directory:", ""]
        for run in res.runs:
            commit = (
                f"`{run['commit'][:12]}`"
                if run.get("commit")
                else "unknown (not run from a git checkout)"
            )
            dirty = " (with uncommitted changes)" if run.get("dirty") else ""
            took = f", {run['elapsed_s']:.0f} s" if "elapsed_s" in run else ""
            lines.append(
                f"- {run.get('started', '?')}: `{run.get('command') or 'sass experiment run'}` "
                f"— {run.get('ran', run.get('trials', '?'))} trials on the {run.get('backend')} "
                f"backend ({run.get('workers')} workers{took}), commit {commit}{dirty}"
            )
        lines.append("")
    lines += ["## The claims", ""]
    lines += _table(
        ["#", "paper claim (SPEC §7)", "what we measured", "verdict"],
        [[str(i + 1), c.text, c.measured or "—", f"**{c.verdict}**"] for i, c in enumerate(claims)],
    )
    lines.append("")
    for i, c in enumerate(claims):
        lines += [
            f"### {i + 1}. {c.text}",
            "",
            f"Source: {c.source}. Verdict: **{c.verdict}**.",
            "",
        ]
        lines += [f"- {d}" for d in c.details] or [
            "- not measured: the experiment is not in this run"
        ]
        if c.why:
            lines += ["", "Why:", ""] + [f"- {w}" for w in c.why]
        lines.append("")
    lines += _table_ii(res)
    lines += ["", *_experiment_tables(res)]
    lines += [
        "## How to read this",
        "",
        f"- A comparison is **{SUPPORTED}** when the claimed direction holds on average and "
        f"the paired Wilcoxon signed-rank test over seeds gives p < {ALPHA}; "
        f"**{CONTRADICTED}** when the opposite holds at p < {ALPHA}; otherwise there is no "
        "significant difference (or the runs are identical). A claim is supported when all "
        "its comparisons are, partly supported when some are.",
        "- `conflicts.paper` is the paper's measure and the headline: per robot, the ticks "
        "(routing rounds) it was held still short of its goal, summed over robots. Our "
        "per-stage conflicts (`conflicts.total`) add the stages' disagreements (selection, "
        "formation, routing), the formation vertices a robot found taken by one ahead of it, "
        "and the potential collisions routing detected. Energy is battery % summed over "
        "robots: moving, held still short of the goal (idle rate), seated performing a task "
        "(performing rate), standing without a goal (idle rate) and communication.",
        "- Each claim is checked for the faithful variant (the paper's system: "
        "`paper-stop-go`, every robot in every routing round) and for the improved planner "
        "(`priority-stop-go`, proposals within collision reach), each on its own cells and "
        "the same seeds; `[faithful]` and `[improved]` mark the comparisons.",
        "- Model choices behind the numbers are in `docs/model.md`. Metric definitions:",
        "",
    ]
    lines += [f"  - `{m.name}`: {m.description} ({m.unit})" for m in METRICS.values() if m.unit]
    lines += [
        "",
        f"_Generated {datetime.date.today().isoformat()} by `sass experiment report`._",
        "",
    ]
    return "\n".join(lines)


def _rel(path: str) -> str:
    from ..scenario.schema import PROJECT_ROOT

    try:
        return str(Path(path).resolve().relative_to(PROJECT_ROOT))
    except ValueError:
        return path


def write_report(directory: str | Path, *, output: str | Path | None = None) -> Path:
    res = Results(directory)
    path = Path(output) if output else res.directory / REPORT
    path.write_text(render(res), encoding="utf-8")
    return path
