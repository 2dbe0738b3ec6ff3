"""
The experimental protocol of the thesis (section 4.2) as a command line and a small library.

- :mod:`~sb3_hindsight.experiments.config`: rl-zoo style config files (``zoo_configs/<algo>.yml``), overrides,
  grids and the resolved :class:`~sb3_hindsight.experiments.config.RunConfig` with its hashes.
- :mod:`~sb3_hindsight.experiments.runner`: one training run, and resumable sweeps on a local process pool or Ray.
- :mod:`~sb3_hindsight.experiments.report`: tables, learning curves and sensitivity plots from ``evaluations.npz``.
- :mod:`~sb3_hindsight.experiments.metadata`: package versions and git revision recorded in every result file.
- :mod:`~sb3_hindsight.experiments.cli`: the ``sb3-hindsight`` command (``train``, ``sweep``, ``report``).
- :mod:`~sb3_hindsight.experiments.zoo`: training our algorithms with rl-baselines3-zoo's own ``train``.

The evaluation and stopping callbacks live in :mod:`sb3_hindsight.evaluation`.
"""
