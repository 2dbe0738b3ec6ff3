"""
Results report in the thesis's format (section 4.2), computed from ``evaluations.npz`` files.

- *Average performance* of a run: the mean over its evaluation points of the mean greedy return.
- A *setting* is a config less its seed; its runs give mean and population std of average performance.
- Per algorithm (label), environment and batch size, the best setting maximises mean minus std; the results
  table shows it as ``mean ± std`` (thesis Tables 4.3-4.5: algorithms as rows, environment and batch size as
  columns).
- Learning curves: mean over runs of the best setting with a 95% bootstrapped confidence band
  (:func:`scipy.stats.bootstrap`), every algorithm of an environment and batch size on one plot.
- Hyperparameter sensitivity: every setting's average performance, sorted best to worst, per algorithm.

Every folder below the log folder that holds an ``evaluations.npz`` counts as a run (hidden folders, e.g. the
temporary folders of runs in flight, are skipped). The run's config and seed come from the file's ``metadata``
(written by :class:`~sb3_hindsight.evaluation.GreedyEvalCallback`); files without it (e.g. from SB3's
``EvalCallback``) are grouped by their rl-zoo path ``<algo>/<env>_<id>``.
"""

from __future__ import annotations

import inspect
import json
import math
import re
import warnings
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hindsight.evaluation import load_evaluations
from sb3_hindsight.experiments.config import default_label, setting_hash

#: Column order and display names of the thesis's environments.
ENV_NAMES: dict[str, str] = {
    "sb3_hindsight/BitFlipping8-v0": "Bit flipping (8 bits)",
    "sb3_hindsight/BitFlipping-v0": "Bit flipping (8 bits)",
    "sb3_hindsight/BitFlipping16-v0": "Bit flipping (16 bits)",
    "sb3_hindsight/EmptyRoom-v0": "Empty room",
    "sb3_hindsight/FourRooms-v0": "Four rooms",
    "sb3_hindsight/MsPacmanGoal-v0": "Ms. Pac-man",
    "sb3_hindsight/FetchPushDiscrete-v0": "FetchPush",
}
#: Optimal expected returns (REFERENCE.md), shown as a table row and a dashed line on learning curves.
OPTIMUM: dict[str, float] = {
    "sb3_hindsight/BitFlipping8-v0": 4.992,
    "sb3_hindsight/BitFlipping-v0": 4.992,
    "sb3_hindsight/BitFlipping16-v0": 9.000,
    "sb3_hindsight/EmptyRoom-v0": 21.917,
    "sb3_hindsight/FourRooms-v0": 18.841,
}
#: Row order of the thesis's estimators.
LABEL_ORDER = ("HPG", "GCPG", "HPG+B", "GCPG+B", "HAC_MC", "HAC_B", "HAHC_MC", "HAHC_B")


@dataclass
class Run:
    """
    One run's evaluations.

    :param path: the run folder
    :param config: its resolved config (``RunConfig.to_dict()``), possibly partial for foreign files
    :param seed: its seed (``None`` if unknown)
    :param label: algorithm label
    :param env_id: env id
    :param batch_size: training batch size (``None`` if unknown)
    :param setting: setting hash (config less seed)
    :param batches: training batches done at each evaluation point
    :param returns: per evaluation point, the episodes' returns, shape ``(n_evals, n_episodes)``
    :param successes: same shape, success flags (empty when absent)
    """

    path: Path
    config: dict[str, Any]
    seed: int | None
    label: str
    env_id: str
    batch_size: int | None
    setting: str
    batches: np.ndarray
    returns: np.ndarray
    successes: np.ndarray

    @property
    def curve(self) -> np.ndarray:
        """Mean return at each evaluation point."""
        return self.returns.mean(axis=1)

    @property
    def average_performance(self) -> float:
        """Mean over evaluation points of the mean return."""
        return float(self.curve.mean())


@dataclass
class Setting:
    """
    The runs of one setting (config less seed).

    :param label: algorithm label
    :param env_id: env id
    :param batch_size: batch size
    :param setting: setting hash
    :param config: the setting's config (of its first run, seed removed)
    :param runs: its runs
    """

    label: str
    env_id: str
    batch_size: int | None
    setting: str
    config: dict[str, Any]
    runs: list[Run] = field(default_factory=list)

    @property
    def performances(self) -> np.ndarray:
        """Average performance of every run."""
        return np.array([r.average_performance for r in self.runs])

    @property
    def mean(self) -> float:
        """Mean across runs of average performance."""
        return float(self.performances.mean())

    @property
    def std(self) -> float:
        """Population standard deviation across runs of average performance."""
        return float(self.performances.std(ddof=0))

    @property
    def score(self) -> float:
        """Ranking score: mean minus std (Duan et al., 2016)."""
        return self.mean - self.std

    def curves(self) -> tuple[np.ndarray, np.ndarray]:
        """
        :return: ``(batches, curves)`` with ``curves`` of shape ``(n_runs, n_points)``, truncated to the shortest run
        """
        n = min(len(r.curve) for r in self.runs)
        if any(len(r.curve) != n for r in self.runs):
            warnings.warn(
                f"runs of setting {self.setting} ({self.label}) have different numbers of evaluations; truncated to {n}.",
                stacklevel=2,
            )
        return self.runs[0].batches[:n], np.stack([r.curve[:n] for r in self.runs])


def _column_key(env_id: str, batch_size: int | None) -> tuple[int, str, int]:
    order = list(ENV_NAMES)
    return (order.index(env_id) if env_id in order else len(order), env_id, batch_size or 0)


def _label_key(label: str) -> tuple[int, str]:
    return (LABEL_ORDER.index(label) if label in LABEL_ORDER else len(LABEL_ORDER), label)


def _read_run(npz: Path) -> Run | None:
    try:
        data = load_evaluations(npz)
    except (OSError, ValueError, KeyError) as error:
        warnings.warn(f"skipping unreadable {npz}: {error}")
        return None
    returns = np.asarray(data.get("results"), dtype=np.float64)
    if returns.ndim != 2 or returns.shape[0] == 0:
        warnings.warn(f"skipping {npz}: no evaluations.")
        return None
    meta = data["metadata"]
    config = dict(meta.get("config") or {})
    run_dir = npz.parent
    if not config:  # a foreign file: rl-zoo layout <algo>/<env>_<id>/evaluations.npz
        config = {"algo": run_dir.parent.name, "env_id": re.sub(r"_\d+$", "", run_dir.name)}
    algo = str(config.get("algo", run_dir.parent.name))
    hyperparams = config.get("hyperparams") or {}
    batch_size = hyperparams.get("batch_size")
    label = config.get("label") or meta.get("label") or default_label(algo, hyperparams)
    n = returns.shape[0]
    batches = np.asarray(data["batches"]) if "batches" in data else np.arange(n)
    successes = np.asarray(data["successes"]) if "successes" in data else np.zeros((0, 0))
    return Run(
        path=run_dir,
        config=config,
        seed=meta.get("seed", config.get("seed")),
        label=str(label),
        env_id=str(config.get("env_id", "unknown")),
        batch_size=int(batch_size) if batch_size is not None else None,
        setting=setting_hash(config),
        batches=batches,
        returns=returns,
        successes=successes,
    )


def load_runs(log_folder: str | Path) -> list[Run]:
    """
    :param log_folder: results root
    :return: every run below it (folders holding ``evaluations.npz``; hidden folders skipped)
    """
    root = Path(log_folder)
    runs = []
    for npz in sorted(root.rglob("evaluations.npz")):
        if any(part.startswith(".") for part in npz.relative_to(root).parts[:-1]):
            continue
        run = _read_run(npz)
        if run is not None:
            runs.append(run)
    return runs


def group_settings(runs: Iterable[Run]) -> list[Setting]:
    """
    :param runs: runs
    :return: their settings, ordered by column (env, batch size), label, then best score first
    """
    settings: dict[tuple[str, str], Setting] = {}
    for run in runs:
        key = (run.label, run.setting)
        if key not in settings:
            config = {k: v for k, v in run.config.items() if k != "seed"}
            settings[key] = Setting(run.label, run.env_id, run.batch_size, run.setting, config)
        settings[key].runs.append(run)

    def order(s: Setting) -> tuple:
        return (_column_key(s.env_id, s.batch_size), _label_key(s.label), -s.score, -s.mean, s.setting)

    return sorted(settings.values(), key=order)


def best_settings(settings: Iterable[Setting]) -> dict[tuple[str, int | None, str], Setting]:
    """
    :param settings: settings
    :return: ``{(env id, batch size, label): the setting with the highest mean minus std}`` (ties: higher mean)
    """
    best: dict[tuple[str, int | None, str], Setting] = {}
    for s in settings:
        key = (s.env_id, s.batch_size, s.label)
        if key not in best or (s.score, s.mean) > (best[key].score, best[key].mean):
            best[key] = s
    return best


def bootstrap_band(
    curves: np.ndarray,
    confidence_level: float = 0.95,
    n_resamples: int = 9999,
    method: str = "percentile",
    seed: int | None = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Mean curve and bootstrapped confidence band of the mean, point by point.

    :param curves: shape ``(n_runs, n_points)``
    :param confidence_level: e.g. 0.95
    :param n_resamples: bootstrap resamples
    :param method: :func:`scipy.stats.bootstrap` method (``"percentile"``, ``"basic"`` or ``"BCa"``)
    :param seed: seed of the resampling
    :return: ``(mean, low, high)``, each of shape ``(n_points,)``; with fewer than two runs, or where the band is
        undefined (e.g. BCa on constant data), the band collapses to the mean
    """
    from scipy import stats

    curves = np.asarray(curves, dtype=np.float64)
    mean = curves.mean(axis=0)
    if curves.shape[0] < 2:
        return mean, mean.copy(), mean.copy()
    rng_arg = "rng" if "rng" in inspect.signature(stats.bootstrap).parameters else "random_state"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", getattr(stats, "DegenerateDataWarning", RuntimeWarning))
        warnings.simplefilter("ignore", RuntimeWarning)
        result = stats.bootstrap(
            (curves,),
            np.mean,
            axis=0,
            vectorized=True,
            confidence_level=confidence_level,
            n_resamples=n_resamples,
            method=method,
            batch=max(1, min(n_resamples, 2_000_000 // max(1, curves.size))),
            **{rng_arg: np.random.default_rng(seed)},
        )
    low = np.where(np.isfinite(result.confidence_interval.low), result.confidence_interval.low, mean)
    high = np.where(np.isfinite(result.confidence_interval.high), result.confidence_interval.high, mean)
    return mean, low, high


def env_display_name(env_id: str) -> str:
    """
    :param env_id: env id
    :return: the thesis's name of the environment, or the id
    """
    return ENV_NAMES.get(env_id, env_id)


def _column_title(env_id: str, batch_size: int | None) -> str:
    return f"{env_display_name(env_id)}, batch size {batch_size}" if batch_size else env_display_name(env_id)


def _slug(env_id: str, batch_size: int | None) -> str:
    name = env_id.split("/")[-1]
    return re.sub(r"[^A-Za-z0-9._-]+", "_", f"{name}_bs{batch_size}" if batch_size else name)


def _varying_hyperparams(settings: Sequence[Setting]) -> dict[str, list[str]]:
    """Per setting hash, ``key=value`` strings of the config entries that differ across ``settings``."""

    def flat(s: Setting) -> dict[str, str]:
        out = {k: json.dumps(v, sort_keys=True, default=str) for k, v in s.config.get("hyperparams", {}).items()}
        out.update({k: json.dumps(s.config.get(k), default=str) for k in ("n_batches", "eval_freq", "n_eval_episodes")})
        return out

    flats = {s.setting: flat(s) for s in settings}
    keys = sorted({k for f in flats.values() for k in f})
    varying = [k for k in keys if len({f.get(k) for f in flats.values()}) > 1]
    if not varying:
        varying = [k for k in keys if "learning_rate" in k]
    return {h: [f"{k}={f[k]}" for k in varying if k in f] for h, f in flats.items()}


def _fmt(x: float, digits: int = 2) -> str:
    return "nan" if math.isnan(x) else f"{x:.{digits}f}"


def count_noun(n: int, noun: str) -> str:
    """``1 run``, ``2 runs``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def results_table(settings: Sequence[Setting], digits: int = 2) -> str:
    """
    :param settings: all settings
    :param digits: decimals
    :return: Markdown table: algorithms as rows, (env, batch size) as columns, ``mean ± std`` of the best setting;
        the best mean of a column (of two or more entries) in bold; an ``optimum`` row where known
    """
    best = best_settings(settings)
    columns = sorted({(e, b) for e, b, _ in best}, key=lambda c: _column_key(*c))
    labels = sorted({label for _, _, label in best}, key=_label_key)
    lines = ["| | " + " | ".join(_column_title(*c) for c in columns) + " |", "|---" * (len(columns) + 1) + "|"]
    top = {c: max(s.mean for (e, b, _), s in best.items() if (e, b) == c) for c in columns}
    entries = {c: sum((e, b) == c for e, b, _ in best) for c in columns}
    for label in labels:
        cells = []
        for env_id, batch_size in columns:
            s = best.get((env_id, batch_size, label))
            if s is None:
                cells.append("")
                continue
            text = f"{_fmt(s.mean, digits)} ± {_fmt(s.std, digits)}"
            bold = s.mean == top[(env_id, batch_size)] and entries[(env_id, batch_size)] > 1
            cells.append(f"**{text}**" if bold else text)
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    if any(e in OPTIMUM for e, _ in columns):
        lines.append("| optimum | " + " | ".join(_fmt(OPTIMUM[e], digits) if e in OPTIMUM else "" for e, _ in columns) + " |")
    return "\n".join(lines)


def best_settings_table(settings: Sequence[Setting], digits: int = 3) -> str:
    """
    :param settings: all settings
    :return: Markdown table of the best setting per algorithm, env and batch size (ranked by mean minus std)
    """
    by_group: dict[tuple[str, int | None, str], list[Setting]] = defaultdict(list)
    for s in settings:
        by_group[(s.env_id, s.batch_size, s.label)].append(s)
    lines = [
        "| environment | algorithm | settings | runs | mean | std | mean − std | hyperparameters | setting |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    groups = sorted(by_group.items(), key=lambda kv: (_column_key(*kv[0][:2]), _label_key(kv[0][2])))
    for (env_id, batch_size, label), group in groups:
        s = max(group, key=lambda g: (g.score, g.mean))
        params = _varying_hyperparams(group)[s.setting]
        lines.append(
            f"| {_column_title(env_id, batch_size)} | {label} | {len(group)} | {len(s.runs)} | {_fmt(s.mean, digits)} | "
            f"{_fmt(s.std, digits)} | {_fmt(s.score, digits)} | {', '.join(params) or '–'} | `{s.setting}` |"
        )
    return "\n".join(lines)


def _new_figure(width: float = 7.0, height: float = 4.5) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=110)
    FigureCanvasAgg(fig)
    return fig


def _color(index: int, count: int) -> Any:
    """Matplotlib's default cycle for up to 10 lines, tab20 beyond (so no two lines share a colour)."""
    if count <= 10:
        return f"C{index}"
    import matplotlib

    return matplotlib.colormaps["tab20"](index % 20)


def plot_learning_curves(
    settings: Sequence[Setting], path: str | Path, title: str, optimum: float | None = None, **bootstrap_kwargs: Any
) -> None:
    """
    :param settings: one setting per algorithm (all of one env and batch size)
    :param path: PNG to write
    :param title: plot title
    :param optimum: optimal expected return, drawn dashed
    :param bootstrap_kwargs: forwarded to :func:`bootstrap_band`
    """
    fig = _new_figure()
    ax = fig.add_subplot()
    for index, s in enumerate(sorted(settings, key=lambda s: _label_key(s.label))):
        batches, curves = s.curves()
        mean, low, high = bootstrap_band(curves, **bootstrap_kwargs)
        color = _color(index, len(settings))
        ax.plot(batches, mean, color=color, label=f"{s.label} ({count_noun(len(s.runs), 'run')})")
        ax.fill_between(batches, low, high, color=color, alpha=0.25, linewidth=0)
    if optimum is not None:
        ax.axhline(optimum, color="0.4", linestyle="--", linewidth=1, label="optimum")
    ax.set_xlabel("training batches")
    ax.set_ylabel("average return (greedy evaluation)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    fig.tight_layout()
    fig.savefig(path)


def plot_sensitivity(groups: Mapping[str, Sequence[Setting]], path: str | Path, title: str) -> None:
    """
    :param groups: ``{label: its settings}`` (one env and batch size)
    :param path: PNG to write
    :param title: plot title
    """
    fig = _new_figure()
    ax = fig.add_subplot()
    for index, label in enumerate(sorted(groups, key=_label_key)):
        ordered = sorted(groups[label], key=lambda s: -s.mean)
        x = np.arange(1, len(ordered) + 1)
        means = np.array([s.mean for s in ordered])
        stds = np.array([s.std for s in ordered])
        color = _color(index, len(groups))
        ax.plot(x, means, marker="o", markersize=3, color=color, label=f"{label} ({len(ordered)} settings)")
        ax.fill_between(x, means - stds, means + stds, color=color, alpha=0.15, linewidth=0)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("setting (sorted from best to worst)")
    ax.set_ylabel("average performance")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    fig.tight_layout()
    fig.savefig(path)


def settings_records(settings: Sequence[Setting]) -> list[dict[str, Any]]:
    """
    :param settings: settings
    :return: JSON-ready records: label, env, batch size, setting hash, mean, std, score, runs with their seeds
        and average performances, and the config
    """
    best = {id(s) for s in best_settings(settings).values()}
    return [
        {
            "label": s.label,
            "env_id": s.env_id,
            "batch_size": s.batch_size,
            "setting": s.setting,
            "best": id(s) in best,
            "mean": s.mean,
            "std": s.std,
            "score": s.score,
            "runs": [{"seed": r.seed, "average_performance": r.average_performance, "path": str(r.path)} for r in s.runs],
            "config": s.config,
        }
        for s in settings
    ]


def write_report(log_folder: str | Path, out_dir: str | Path | None = None, **bootstrap_kwargs: Any) -> Path:
    """
    Write the report: ``report.md`` embedding the PNGs (learning curves and sensitivity per env and batch size)
    and ``results.json`` (every setting's numbers).

    :param log_folder: results root
    :param out_dir: output folder (default ``<log_folder>/report``)
    :param bootstrap_kwargs: forwarded to :func:`bootstrap_band`
    :return: the path of ``report.md``
    """
    log_folder = Path(log_folder)
    out = Path(out_dir) if out_dir is not None else log_folder / "report"
    runs = [r for r in load_runs(log_folder) if out not in r.path.parents]
    if not runs:
        raise FileNotFoundError(f"no evaluations.npz below {log_folder}.")
    out.mkdir(parents=True, exist_ok=True)
    settings = group_settings(runs)
    best = best_settings(settings)
    columns = sorted({(e, b) for e, b, _ in best}, key=lambda c: _column_key(*c))
    lines = [
        f"# Results: `{log_folder}`",
        "",
        f"{count_noun(len(runs), 'run')}, {count_noun(len(settings), 'setting')}. Average performance of a run: the mean over "
        "its evaluation points of the mean greedy return; cells give mean ± population std across runs of the best "
        "setting per algorithm (ranked by mean − std); bold: the best mean of a column.",
        "",
        "## Average performance",
        "",
        results_table(settings),
        "",
        "## Best settings",
        "",
        best_settings_table(settings),
        "",
    ]
    for env_id, batch_size in columns:
        title = _column_title(env_id, batch_size)
        slug = _slug(env_id, batch_size)
        chosen = [s for (e, b, _), s in best.items() if (e, b) == (env_id, batch_size)]
        curves_png = f"learning_curves_{slug}.png"
        plot_learning_curves(chosen, out / curves_png, title, OPTIMUM.get(env_id), **bootstrap_kwargs)
        groups: dict[str, list[Setting]] = defaultdict(list)
        for s in settings:
            if (s.env_id, s.batch_size) == (env_id, batch_size):
                groups[s.label].append(s)
        sensitivity_png = f"sensitivity_{slug}.png"
        plot_sensitivity(groups, out / sensitivity_png, title)
        level = int(round(100 * bootstrap_kwargs.get("confidence_level", 0.95)))
        lines += [
            f"## {title}",
            "",
            f"Learning curves (best setting per algorithm; mean over runs, {level}% bootstrapped confidence band):",
            "",
            f"![learning curves, {title}]({curves_png})",
            "",
            "Hyperparameter sensitivity (every setting's average performance, sorted best to worst; band: ± std):",
            "",
            f"![hyperparameter sensitivity, {title}]({sensitivity_png})",
            "",
        ]
    (out / "results.json").write_text(json.dumps(settings_records(settings), indent=2, sort_keys=True, default=str))
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return report
