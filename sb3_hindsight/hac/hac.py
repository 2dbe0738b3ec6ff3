"""HAC: the hindsight actor-critic (thesis 3.3)."""

from __future__ import annotations

from sb3_hindsight.common.actor_critic import ActorCritic, MonteCarloCritic, TDCritic


class HAC(ActorCritic):
    """
    Hindsight actor-critic (thesis 3.3): the advantage formulation of the hindsight policy gradient.

    The factor of ``grad log pi(a_t|s_t,g)`` for every hindsight goal ``g`` is the weighted per-decision
    importance weight of ``a_t`` (ratio product over ``a_0 .. a_t``, normalised over the batch's episodes, as
    in :class:`~sb3_hindsight.HPG`) times the one-step advantage ``r_{t+1}(g) + V(s_{t+1},g,t+1) - V(s_t,g,t)``
    (eq. 3.8-3.9; ``V(s_{t+1}) = 0`` after the relabelled episode's last action). The state-value critic of
    (state, goal, time step) is fit on the original goals only:

    - ``critic="mc"`` (HAC_MCCRITIC): regression on the empirical return-to-go;
    - ``critic="td"`` (HAC_BCRITIC): TD(0), target ``r_{t+1} + V(s_{t+1})`` (0 after the last state).

    The critic sees the 1-based time step of each state, raw by default; ``policy_kwargs=dict(time_scale=1 /
    horizon)`` feeds it normalised to ``(0, 1]``.

    The defaults are the best settings the searches found on bit flipping 8 and empty room at batch size 2
    (``benchmarks/results/RESULTS.md``): policy rate 1e-3 and critic rate 1e-6 (bit flipping 8: HAC_MC 4.55, HAC_B
    4.57, against 3.40 and 3.04 at the thesis grid's best, 5e-4 / 1e-5).

    Logged: ``train/policy_loss``, ``train/critic_loss``, ``train/explained_variance`` (critic predictions
    against their targets before the step), ``train/advantage`` (mean over the relabelled actions),
    ``train/rewarded_term`` / ``train/unrewarded_term`` (the batch's sums of the actor's factor ``w * A`` over the
    actions whose relabelled reward is non-zero / zero) and ``train/effective_sample_size`` (of the importance
    weights).

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param critic: ``"mc"`` (Monte-Carlo) or ``"td"`` (bootstrapped).
    :param critic_learning_rate: learning rate of the critic.
    :param critic_steps: critic Adam steps per batch (default 1, as the thesis).
    :param max_active_goals: hindsight goals sampled per episode (``None``: all achieved goals of the batch).
    :param bootstrap_cut_short: ``True``: where a relabelled episode's data stops before its goal was achieved because
        the episode ended at the goal it pursued, the advantage bootstraps ``V`` of the state the data stops in;
        ``False``: the thesis's rule, ``V = 0`` after every episode's last state.
    :param include_pursued_goals: ``True``: the actor's goal set holds the goals the episodes pursued as well as the
        achieved ones (with a critic an unreached goal's advantage is not 0); ``False``: achieved goals only, as the
        thesis.
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    critic_classes = {"mc": MonteCarloCritic, "td": TDCritic}
