"""
The experimental protocol of the thesis (section 4.2) as a command line and a small library.

- :mod:`~sb3_hindsight.experiments.config`: rl-zoo style config files (``zoo_configs/<algo>.yml``), overrides,
  grids and the resolved :class:`~sb3_hindsight.experiments.config.RunConfig` with its hashes.
- :mod:`~sb3_hindsight.experiments.training`: one training run, continued from its checkpoint when it has one.
- :mod:`~sb3_hindsight.experiments.scheduling`: resumable sweeps on a local process pool or Ray, and their dry runs.
- :mod:`~sb3_hindsight.experiments.storage`: the folders of finished runs, stored atomically.
- :mod:`~sb3_hindsight.experiments.checkpoint`: checkpoints of runs in progress.
- :mod:`~sb3_hindsight.experiments.report`: tables, learning curves and sensitivity plots from ``evaluations.npz``.
- :mod:`~sb3_hindsight.experiments.cli`: the ``sb3-hindsight`` command (``train``, ``sweep``, ``report``).
- :mod:`~sb3_hindsight.experiments.zoo`: training our algorithms with rl-baselines3-zoo's own ``train``.

The evaluation and stopping callbacks live in :mod:`sb3_hindsight.evaluation`, the provenance recorded in every
result file in :mod:`sb3_hindsight.common.metadata`.
"""
