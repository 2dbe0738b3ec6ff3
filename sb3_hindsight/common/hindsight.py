"""The hindsight estimators as small pure tensor functions.

Every equation of the thesis that an algorithm uses has exactly one home here. The functions take and
return ``torch`` tensors and know nothing of environments, policies or optimisers.

Shapes (``E`` episodes of a batch, ``G`` hindsight goals, ``T`` action slots, padded):

- ``log_probs``: ``[E, G, T]`` -- ``log pi(a_t | s_t, g)`` for every hindsight goal ``g``;
- ``original_log_probs``: ``[E, T]`` -- ``log pi(a_t | s_t, g_i)`` for the goal each episode pursued;
- ``action_mask``: ``[E, T]`` -- ``True`` where ``a_t`` is a real action of episode ``i``;
- ``rewards``: ``[E, G, T]`` -- the relabelled reward ``r_{t+1}(g)`` that follows ``a_t``, already zero
  after the first state that achieves ``g`` (the relabelled episode ends there);
- ``alive``: ``[E, G, T]`` -- ``True`` where ``a_t`` belongs to the relabelled episode of goal ``g``.

Index convention: ``t`` is 0-based over actions; the reward after ``a_t`` is ``r_{t+1}`` and the
per-decision importance weight of that reward is the ratio product over ``a_0 .. a_t`` (inclusive).
"""

from __future__ import annotations

import math

import torch as th


def taken_action_values(values: th.Tensor, actions: th.Tensor) -> th.Tensor:
    """
    The entries of the actions taken, ``out[i, g, t] = values[i, g, t, actions[i, t]]``.

    :param values: ``[E, G, T, n_actions]`` one entry per action (log-probabilities, action values).
    :param actions: ``[E, T]`` action indices.
    :return: ``[E, G, T]``.
    """
    index = actions.long().reshape(actions.shape[0], 1, actions.shape[1], 1).expand(*values.shape[:-1], 1)
    return values.gather(-1, index).squeeze(-1)


def log_ratio_cumsum(log_probs: th.Tensor, original_log_probs: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    Log of the per-decision importance ratios ``rho[i, g, t] = prod_{k<=t} pi(a_k|s_k,g) / pi(a_k|s_k,g_i)``.

    Accumulated in log space (no overflow for long episodes); padded actions add nothing.

    :param log_probs: ``[E, G, T]`` log-probabilities under the hindsight goals.
    :param original_log_probs: ``[E, T]`` log-probabilities under the original goals.
    :param action_mask: ``[E, T]`` real actions.
    :return: ``[E, G, T]`` cumulative log-ratios (carry no gradient).
    """
    log_ratios = (log_probs - original_log_probs.unsqueeze(1)).detach()
    return th.cumsum(log_ratios * action_mask.unsqueeze(1), dim=-1)


def episode_log_ratio(log_ratio_cum: th.Tensor) -> th.Tensor:
    """
    Log of the whole-trajectory ratio ``prod_k pi(a_k|s_k,g) / pi(a_k|s_k,g_i)`` of each episode and goal.

    :param log_ratio_cum: ``[E, G, T]`` output of :func:`log_ratio_cumsum`.
    :return: ``[E, G, 1]``.
    """
    # Padded slots repeat the last cumulative value, so the final slot holds the whole product.
    return log_ratio_cum[..., -1:]


def normalized_weights(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    Weighted importance sampling: ``w[i, g, t] = rho[i, g, t] / sum_j rho[j, g, t]`` over the episodes.

    Computed as a masked softmax over the episode dimension, so log-ratios of +-1000 stay finite. Slots
    that no episode reaches get weight 0.

    :param log_rho: ``[E, G, T]`` log importance ratios.
    :param action_mask: ``[E, T]`` real actions (only those take part in the normalisation).
    :return: ``[E, G, T]`` weights summing to 1 over ``E`` wherever some episode has an action.
    """
    mask = action_mask.unsqueeze(1).expand_as(log_rho)
    masked = log_rho.masked_fill(~mask, float("-inf"))
    log_norm = th.logsumexp(masked, dim=0, keepdim=True)
    weights = th.exp(masked - log_norm)
    return th.nan_to_num(weights, nan=0.0)


def unnormalized_weights(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    Ordinary importance sampling: ``rho[i, g, t]`` itself (the ``1/N`` is applied by the loss).

    Unlike the weighted weights these are unbounded: a log-ratio beyond ``log`` of the dtype's largest number gives
    ``inf`` (see :func:`overflowed`); padded slots are exactly 0, never ``inf * 0``.

    :param log_rho: ``[E, G, T]`` log importance ratios.
    :param action_mask: ``[E, T]`` real actions.
    :return: ``[E, G, T]`` ratios, 0 at padded slots.
    """
    return th.exp(log_rho).masked_fill(~action_mask.unsqueeze(1), 0.0)


def overflowed(weights: th.Tensor) -> bool:
    """
    Whether an importance weight is not finite: ordinary importance sampling's ratio products overflow where one goal
    makes a trajectory vastly more likely than the goal it pursued.

    :param weights: any weights.
    :return: ``True`` if some weight is ``inf`` or NaN.
    """
    return not bool(th.isfinite(weights).all())


def hindsight_weights(
    log_probs: th.Tensor,
    original_log_probs: th.Tensor,
    action_mask: th.Tensor,
    weighted: bool = True,
    per_decision: bool = True,
    importance_weights: bool = True,
) -> th.Tensor:
    """
    The importance weight of the reward that follows each action, for every hindsight goal.

    :param log_probs: ``[E, G, T]`` log-probabilities under the hindsight goals.
    :param original_log_probs: ``[E, T]`` log-probabilities under the original goals.
    :param action_mask: ``[E, T]`` real actions.
    :param weighted: normalise the ratios over the episodes of the batch (weighted importance sampling).
    :param per_decision: the reward after ``a_t`` is weighted by the ratios up to ``a_t`` (eq. 3.2/3.6)
        instead of the whole trajectory's ratio (eq. 3.1).
    :param importance_weights: ``False`` gives the thesis ablation: every weight is 1 (the ``1/N`` of the
        loss remains).
    :return: ``[E, G, T]`` weights; they carry no gradient.
    """
    mask = action_mask.unsqueeze(1).expand_as(log_probs)
    if not importance_weights:
        return mask.to(log_probs.dtype)
    log_rho = log_ratio_cumsum(log_probs, original_log_probs, action_mask)
    if per_decision:
        return normalized_weights(log_rho, action_mask) if weighted else unnormalized_weights(log_rho, action_mask)
    # Whole-trajectory ratios: one weight per (episode, goal), normalised over every episode of the batch.
    has_actions = action_mask.any(dim=1, keepdim=True)
    log_rho = episode_log_ratio(log_rho)
    weights = normalized_weights(log_rho, has_actions) if weighted else unnormalized_weights(log_rho, has_actions)
    return weights.expand_as(mask).masked_fill(~mask, 0.0)


def reverse_cumsum(values: th.Tensor, gamma: float = 1.0) -> th.Tensor:
    """
    ``out[..., t] = sum_{t' >= t} gamma^(t' - t) values[..., t']`` along the last dimension.

    :param values: any tensor (finite where ``gamma < 1``).
    :param gamma: discount factor in (0, 1].
    :return: tensor of the same shape.
    """
    if gamma == 1.0:
        return values.flip(-1).cumsum(-1).flip(-1)
    steps = th.arange(values.shape[-1], device=values.device)
    lags = (steps[None, :] - steps[:, None]).to(values.dtype)  # [t, t'] = t' - t
    discounts = th.where(lags >= 0, gamma ** lags.clamp(min=0), 0.0)
    return values @ discounts.T


def returns_to_go(rewards: th.Tensor, gamma: float = 1.0) -> th.Tensor:
    """
    Return that follows each action: ``sum_{t' >= t} gamma^(t' - t) r_{t'+1}`` (eq. 2.43 at ``gamma = 1``).

    :param rewards: ``[..., T]`` reward after each action (0 at padded slots).
    :param gamma: discount factor in (0, 1].
    :return: ``[..., T]``.
    """
    return reverse_cumsum(rewards, gamma)


def weighted_returns(weights: th.Tensor, rewards: th.Tensor, gamma: float = 1.0) -> th.Tensor:
    """
    The HPG return term of each action: ``sum_{t' >= t} gamma^(t' - t) w[i, g, t'] * r_{t'+1}(g)`` (eq. 3.2 / 3.6
    at ``gamma = 1``). Discounting leaves the importance weight of each reward as it is.

    A zero reward contributes 0 whatever its weight (an overflowed ordinary weight must not turn it into NaN).

    :param weights: ``[E, G, T]`` from :func:`hindsight_weights`.
    :param rewards: ``[E, G, T]`` relabelled rewards.
    :param gamma: discount factor in (0, 1].
    :return: ``[E, G, T]``.
    """
    return reverse_cumsum(th.where(rewards != 0, weights * rewards, 0.0), gamma)


def policy_gradient_loss(log_probs: th.Tensor, returns: th.Tensor, mask: th.Tensor) -> th.Tensor:
    """
    Surrogate loss whose gradient is the (hindsight) policy gradient estimate.

    ``-(1/N) sum_i sum_g sum_t log pi(a_t|s_t,g) * returns[i,g,t]``: goals are summed with weight 1
    (uniform goal distribution assumed) and episodes averaged.

    :param log_probs: ``[E, ..., T]`` log-probabilities (with gradient).
    :param returns: same shape, the (weighted) return or advantage term (no gradient).
    :param mask: same shape (or broadcastable), which terms count.
    :return: scalar loss.
    """
    n_episodes = log_probs.shape[0]
    return -(log_probs * returns.detach() * mask).sum() / n_episodes


def hpg_return_term(
    weights: th.Tensor, rewards: th.Tensor, alive: th.Tensor, baseline: th.Tensor | None = None, gamma: float = 1.0
) -> th.Tensor:
    """
    The factor multiplying ``grad log pi(a_t|s_t,g)`` in HPG (eq. 3.6) and HPG+B (eq. 3.4-3.5).

    :param weights: ``[E, G, T]`` importance weights of the reward after each action.
    :param rewards: ``[E, G, T]`` relabelled rewards (cut after the goal is first achieved).
    :param alive: ``[E, G, T]`` actions that belong to the relabelled episode.
    :param baseline: optional ``[E, G, T]`` value estimates ``b(s_t, g, t)``; subtracted with the weight
        of the same action, ``w[i, g, t] * b``.
    :param gamma: discount factor of the return (1: the thesis's undiscounted return).
    :return: ``[E, G, T]`` (zero where not alive).
    """
    term = weighted_returns(weights, rewards, gamma)
    if baseline is not None:
        term = term - weights * baseline.detach()
    return term.masked_fill(~alive, 0.0)


def gcpg_return_term(
    rewards: th.Tensor, action_mask: th.Tensor, baseline: th.Tensor | None = None, gamma: float = 1.0
) -> th.Tensor:
    """
    The factor multiplying ``grad log pi(a_t|s_t,g_i)`` in GCPG (eq. 2.43) and GCPG+B (eq. 2.44).

    :param rewards: ``[E, T]`` rewards of the original goals.
    :param action_mask: ``[E, T]`` real actions.
    :param baseline: optional ``[E, T]`` value estimates ``b(s_t, g_i, t)``.
    :param gamma: discount factor of the return (1: the thesis's undiscounted return).
    :return: ``[E, T]``.
    """
    term = returns_to_go(rewards, gamma)
    if baseline is not None:
        term = term - baseline.detach()
    return term * action_mask


def td_targets(
    rewards: th.Tensor,
    next_values: th.Tensor,
    alive: th.Tensor,
    bootstrap: th.Tensor | None = None,
    gamma: float = 1.0,
) -> th.Tensor:
    """
    One-step TD(0) targets ``r_{t+1} + gamma V(s_{t+1})``, with ``V = 0`` after the last state of an episode unless
    its data was cut short there.

    :param rewards: ``[..., T]`` reward after each action.
    :param next_values: ``[..., T]`` value of the state after each action (no gradient).
    :param alive: ``[..., T]`` real actions of the (relabelled) episode.
    :param bootstrap: optional ``[..., T]``, ``True`` at the last action of a relabelled episode whose data was cut
        short (the episode ended at the goal it pursued, not at this one): ``V(s_{t+1})`` counts there too.
    :param gamma: discount factor (1: the thesis's undiscounted targets).
    :return: ``[..., T]``.
    """
    # The state after the last action is terminal or the horizon: its value is 0 unless the data was cut short.
    next_alive = th.zeros_like(alive)
    next_alive[..., :-1] = alive[..., 1:]
    if bootstrap is not None:
        next_alive = next_alive | bootstrap
    return (rewards + gamma * next_values.detach() * next_alive) * alive


def bootstrapped_rewards(rewards: th.Tensor, next_values: th.Tensor, bootstrap: th.Tensor) -> th.Tensor:
    """
    Rewards that end each cut-short relabelled episode with the value of the state its data stops in: a Monte-Carlo
    return over them estimates the return of the unfinished episode, ``sum r + V(s_L)``.

    :param rewards: ``[..., T]`` reward after each action.
    :param next_values: ``[..., T]`` value of the state after each action (no gradient).
    :param bootstrap: ``[..., T]`` the last action of each cut-short relabelled episode (see :func:`td_targets`).
    :return: ``[..., T]``.
    """
    return rewards + next_values.detach() * bootstrap


def effective_sample_size(weights: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    Kish's effective sample size ``(sum w)^2 / sum w^2`` over episodes, averaged over goals and steps.

    :param weights: ``[E, G, T]`` importance weights.
    :param action_mask: ``[E, T]`` real actions.
    :return: scalar tensor in ``[1, E]`` (0 for an empty batch).
    """
    per_slot, weighted = _slot_effective_sample_sizes(weights)
    return per_slot.sum() / weighted.sum().clamp_min(1)


def _slot_effective_sample_sizes(weights: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
    """``[G, T]`` Kish's effective sample size of each (goal, step) (0 where every weight is 0), and where some is not."""
    squares = (weights * weights).sum(0)
    total = weights.sum(0)
    return total * total / squares.clamp_min(th.finfo(weights.dtype).tiny), squares > 0


def goal_effective_sample_sizes(weights: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    Kish's effective sample size over episodes of each goal, averaged over the steps some episode has an action at:
    a goal whose weights all sit on one episode has 1, whatever the others.

    :param weights: ``[E, G, T]`` importance weights.
    :param action_mask: ``[E, T]`` real actions.
    :return: ``[G]`` in ``[1, E]`` (0 for a goal with no weight).
    """
    per_slot, weighted = _slot_effective_sample_sizes(weights)
    return per_slot.sum(-1) / weighted.sum(-1).clamp_min(1)


def max_abs_log_ratio(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """
    The largest ``|log rho|`` over the real actions: how far some goal's ratio product is from 1 (a Gaussian's reaches
    hundreds, where the weights above stay finite only because they are taken in log space).

    :param log_rho: ``[E, G, T]`` from :func:`log_ratio_cumsum`.
    :param action_mask: ``[E, T]`` real actions.
    :return: scalar tensor (0 for an empty batch).
    """
    values = log_rho.abs().masked_fill(~action_mask.unsqueeze(1), 0.0)
    return values.amax() if values.numel() else values.new_zeros(())


# ---------------------------------------------------------------------------------------------------------------
# Actor-critics: HAC (thesis 3.3) and HAHC (thesis 3.4)
#
# Values are indexed by state: ``values[..., t]`` is ``V(s_t, g, t)`` for ``t = 0 .. T`` (``T + 1`` slots, the last
# one the state after the final action), while rewards and masks are indexed by action as above.
# ---------------------------------------------------------------------------------------------------------------
def td_advantages(
    rewards: th.Tensor, values: th.Tensor, alive: th.Tensor, bootstrap: th.Tensor | None = None, gamma: float = 1.0
) -> th.Tensor:
    """
    The one-step advantage estimate ``r_{t+1}(g) + gamma V(s_{t+1}, g, t+1) - V(s_t, g, t)`` of eq. 3.9 (``gamma = 1``).

    ``V(s_{t+1})`` is 0 when the relabelled episode ended with ``a_t`` (the goal was achieved) or ``s_{t+1}`` is
    the episode's last state, unless the data was cut short there (see :func:`td_targets`).

    :param rewards: ``[..., T]`` reward after each action.
    :param values: ``[..., T + 1]`` state values ``V(s_0) .. V(s_T)`` (no gradient flows).
    :param alive: ``[..., T]`` actions of the (relabelled) episode.
    :param bootstrap: optional ``[..., T]`` last actions of cut-short relabelled episodes.
    :param gamma: discount factor.
    :return: ``[..., T]`` (zero where not alive).
    """
    values = values.detach()
    return td_targets(rewards, values[..., 1:], alive, bootstrap, gamma) - values[..., :-1] * alive


def hac_advantage_term(weights: th.Tensor, advantages: th.Tensor, alive: th.Tensor) -> th.Tensor:
    """
    The factor multiplying ``grad log pi(a_t|s_t,g)`` in HAC and HAHC (eq. 3.8-3.9): ``w[i,g,t] * A[i,g,t]``.

    The weight is the per-decision importance weight of the action itself (ratio product over ``a_0 .. a_t``,
    inclusive), as in :func:`hindsight_weights`.

    :param weights: ``[E, G, T]`` importance weights.
    :param advantages: ``[E, G, T]`` from :func:`td_advantages`.
    :param alive: ``[E, G, T]`` actions that belong to the relabelled episode.
    :return: ``[E, G, T]``.
    """
    return weights * advantages.detach() * alive


def hindsight_value_targets(
    log_probs: th.Tensor,
    original_log_probs: th.Tensor,
    action_mask: th.Tensor,
    rewards: th.Tensor,
    correct_first_action: bool = False,
    weighted: bool = True,
) -> th.Tensor:
    """
    Monte-Carlo value targets of every hindsight goal by weighted per-decision importance sampling (eq. 3.10).

    Index translation. The thesis is 1-based with rewards on states: from state ``s_t`` the reward ``r(s_k)``,
    ``k > t``, is weighted by the ratios of ``a_{t+1} .. a_{k-1}``. Here (0-based, reward ``r_{j+1}`` after
    ``a_j``, stored in ``rewards[..., j]``), thesis ``s_t`` is our ``s_u`` with ``u = t - 1`` and thesis
    ``r(s_k)`` is our ``rewards[..., j]`` with ``j = k - 2``; the thesis ratios ``a_{t+1} .. a_{k-1}`` become
    our ``a_{u+1} .. a_j``. So, for state ``s_u`` (``u`` the index of its action ``a_u``)::

        rho[i, g, u, j] = prod_{m = u+1}^{j} pi(a_m|s_m,g) / pi(a_m|s_m,g_i)       (empty product = 1 at j = u)
        target[i, g, u] = sum_{j >= u} rewards[i, g, j] * rho[i, g, u, j] / mean_{i' : a_j exists} rho[i', g, u, j]

    The normalisation is per reward over the episodes of the batch that have an action ``a_j`` (as HPG's
    :func:`normalized_weights`; the thesis's denominator, summed over ``k`` too, would divide the return by
    the number of remaining steps). Dividing by the mean rather than the sum keeps one target per episode, so
    that on-policy (all ratios 1) the target is the episode's own return-to-go and the regression averages the
    targets of the episodes that visit a state.

    The thesis's products leave the state's own action ``a_u`` uncorrected, so the target estimates
    ``sum_a pi(a|s_u,g_i) Q(s_u, a, g)`` rather than ``V(s_u, g)`` for a hindsight goal. ``correct_first_action``
    starts the products at ``a_u`` instead (``rho = prod_{m=u}^{j}``), whose target estimates ``V(s_u, g)``.

    ``weighted=False`` drops the normalisation (ordinary per-decision importance sampling,
    ``target = sum_{j >= u} rewards[i, g, j] * rho[i, g, u, j]``): each episode's target is then an unbiased
    estimate for its own state, whereas the weighted target of a small batch is not (with two episodes of which
    one reaches ``g``, the one that does gets up to twice its return). Unlike the weighted targets (at most ``E``
    times a return), ordinary ones are unbounded: a ratio product that overflows gives an infinite target (never a NaN),
    which HAHC refuses with an error that names it.

    :param log_probs: ``[E, G, T]`` log-probabilities under the goals.
    :param original_log_probs: ``[E, T]`` log-probabilities under the original goals.
    :param action_mask: ``[E, T]`` real actions.
    :param rewards: ``[E, G, T]`` relabelled rewards (cut after the goal is first achieved).
    :param correct_first_action: include ``a_u``'s ratio (``V`` target) instead of the thesis's ``a_{u+1}``.
    :param weighted: normalise over the episodes of the batch (eq. 3.10); ``False``: ordinary importance sampling.
    :return: ``[E, G, T]`` targets of ``V(s_u, g, u)`` (0 at padded slots); they carry no gradient.
    """
    n_episodes, n_goals, horizon = log_probs.shape
    log_rho_cum = log_ratio_cumsum(log_probs, original_log_probs, action_mask)  # prod over a_0 .. a_j
    if correct_first_action:
        start = th.nn.functional.pad(log_rho_cum[..., :-1], (1, 0))  # prod over a_0 .. a_{u-1}
    else:
        start = log_rho_cum  # prod over a_0 .. a_u
    # [E, G, U, J]: log of prod over a_{u+1} .. a_j (or a_u .. a_j); meaningful where j >= u.
    log_rho = log_rho_cum.unsqueeze(2) - start.unsqueeze(3)
    later = th.ones(horizon, horizon, dtype=th.bool, device=log_probs.device).triu()  # [U, J]: j >= u
    if weighted:
        weights = normalized_weights(log_rho.reshape(n_episodes, n_goals * horizon, horizon), action_mask)
        n_alive = action_mask.sum(0).to(weights.dtype)  # episodes with an action a_j
        weights = weights.reshape(n_episodes, n_goals, horizon, horizon) * n_alive
    else:
        weights = th.exp(log_rho.masked_fill(~later, 0.0)) * action_mask.reshape(n_episodes, 1, 1, horizon)
    # A ratio that overflows must not turn a zero reward (or a padded slot) into NaN.
    contributions = th.where(rewards.unsqueeze(2) != 0, weights * rewards.unsqueeze(2), 0.0) * later
    return contributions.sum(-1).detach() * action_mask.unsqueeze(1)


def expected_values(q_values: th.Tensor, probs: th.Tensor) -> th.Tensor:
    """
    State values from action values under the policy, ``V(s, g) = sum_a pi(a|s,g) Q(s, a, g)`` (eq. 3.13).

    :param q_values: ``[..., n_actions]``.
    :param probs: ``[..., n_actions]`` ``pi(. | s, g)`` (no gradient flows into the policy).
    :return: ``[...]``.
    """
    return (probs.detach() * q_values).sum(-1)


def expected_sarsa_targets(
    rewards: th.Tensor,
    next_q_values: th.Tensor,
    next_probs: th.Tensor,
    alive: th.Tensor,
    bootstrap: th.Tensor | None = None,
) -> th.Tensor:
    """
    Goal-conditional Expected SARSA targets (eq. 3.12) of ``Q(s_t, a_t, g, t)``.

    ``r_{t+1}(g) + sum_a pi(a|s_{t+1},g) Q(s_{t+1}, a, g, t+1)``, with 0 for the second term when the relabelled
    episode ended with ``a_t`` or ``s_{t+1}`` is the last state, unless the data was cut short there.

    :param rewards: ``[..., T]`` reward after each action.
    :param next_q_values: ``[..., T, n_actions]`` ``Q(s_{t+1}, ., g)`` (no gradient).
    :param next_probs: ``[..., T, n_actions]`` ``pi(. | s_{t+1}, g)``.
    :param alive: ``[..., T]`` actions of the (relabelled) episode.
    :param bootstrap: optional ``[..., T]`` last actions of cut-short relabelled episodes (see :func:`td_targets`).
    :return: ``[..., T]``.
    """
    return td_targets(rewards, expected_values(next_q_values.detach(), next_probs), alive, bootstrap)


def critic_regression_loss(predictions: th.Tensor, targets: th.Tensor, mask: th.Tensor) -> th.Tensor:
    """
    Mean squared error of a critic over the slots that count.

    :param predictions: any shape (with gradient).
    :param targets: same shape (no gradient).
    :param mask: same shape (or broadcastable).
    :return: scalar loss (0 when nothing counts).
    """
    mask = mask.to(predictions.dtype).expand_as(predictions)
    errors = (predictions - targets.detach()) * mask
    return (errors**2).sum() / mask.sum().clamp(min=1.0)


# ---------------------------------------------------------------------------------------------------------------
# HPPO: the clipped surrogate of the hindsight advantages, reused over epochs
#
# ``values`` are indexed by state as for the actor-critics. The goal dimension ``G`` may hold any goals, the pursued
# ones included; ``weights`` are then the importance weights of each column (1 for a pursued goal).
# ---------------------------------------------------------------------------------------------------------------
def hindsight_gae(
    weights: th.Tensor, deltas: th.Tensor, alive: th.Tensor, gamma: float = 1.0, gae_lambda: float = 1.0
) -> th.Tensor:
    """
    Weighted per-decision GAE: ``A[i, g, t] = sum_{t' >= t} (gamma lambda)^(t' - t) w[i, g, t'] delta[i, g, t']``.

    Each TD error carries the importance weight of its own action, as HPG's rewards do (eq. 3.6). The limits are the
    existing estimators: ``lambda = 0`` is HAC's ``w * delta`` (eq. 3.9), and with ``V = 0`` (``delta = r``) and
    ``lambda = 1`` it is HPG's return term. On-policy (every weight 1) it is Schulman et al.'s GAE.

    :param weights: ``[E, G, T]`` importance weights (no gradient).
    :param deltas: ``[E, G, T]`` TD errors from :func:`td_advantages`.
    :param alive: ``[E, G, T]`` actions of the relabelled episodes.
    :param gamma: discount factor.
    :param gae_lambda: GAE's lambda in [0, 1].
    :return: ``[E, G, T]`` (zero where not alive).
    """
    return weighted_returns(weights.detach(), deltas.detach(), gamma * gae_lambda).masked_fill(~alive, 0.0)


def vtrace_targets(
    values: th.Tensor,
    deltas: th.Tensor,
    step_log_ratios: th.Tensor,
    alive: th.Tensor,
    gamma: float = 1.0,
    gae_lambda: float = 1.0,
) -> th.Tensor:
    """
    Value targets of every goal from the behaviour of the goals pursued: V-trace (Espeholt et al., 2018) with
    truncated per-decision ratios, ``v_t = V_t + sum_{t' >= t} gamma^(t' - t) (prod_{t <= j < t'} c_j) rho_t' delta_t'``,
    ``rho_j = min(1, pi(a_j|s_j,g) / pi(a_j|s_j,g_i))`` and ``c_j = lambda rho_j``.

    The truncation keeps every target within a bounded multiple of the returns whatever the log-ratios (weighted
    importance sampling would need the whole batch). On-policy (every ratio 1) it is the lambda-return,
    GAE's advantage plus ``V`` (what PPO regresses on).

    :param values: ``[E, G, T + 1]`` state values ``V(s_0) .. V(s_T)`` (no gradient).
    :param deltas: ``[E, G, T]`` TD errors from :func:`td_advantages` (zero where not alive).
    :param step_log_ratios: ``[E, G, T]`` ``log pi(a_t|s_t,g) - log pi(a_t|s_t,g_i)`` of each action alone.
    :param alive: ``[E, G, T]`` actions of the relabelled episodes.
    :param gamma: discount factor.
    :param gae_lambda: lambda in [0, 1].
    :return: ``[E, G, T]`` targets of ``V(s_t, g, t)`` (zero where not alive); they carry no gradient.
    """
    log_truncated = step_log_ratios.detach().clamp(max=0.0)
    before = th.cumsum(log_truncated, dim=-1) - log_truncated  # sum_{j < t} log rho_j
    steps = th.arange(deltas.shape[-1], device=deltas.device)
    lags = steps[None, :] - steps[:, None]  # [t, t'] = t' - t
    later = lags >= 0
    # [..., t, t']: log of prod_{t <= j < t'} rho_j (<= 0 where t' >= t, so exp never overflows)
    log_traces = (before.unsqueeze(-2) - before.unsqueeze(-1)).masked_fill(~later, float("-inf"))
    discounts = th.where(later, (gamma * gae_lambda) ** lags.clamp(min=0).to(deltas.dtype), 0.0)
    weighted_deltas = th.exp(log_truncated) * deltas.detach()  # zero once the relabelled episode is over
    corrections = ((th.exp(log_traces) * discounts) * weighted_deltas.unsqueeze(-2)).sum(-1)
    return (values[..., :-1].detach() + corrections) * alive


#: the bound of the log-ratio in :func:`clipped_surrogate_loss` (a ratio of about 5e8)
MAX_LOG_RATIO = 20.0


def clipped_surrogate_loss(
    log_probs: th.Tensor, old_log_probs: th.Tensor, advantages: th.Tensor, mask: th.Tensor, clip_range: float, scale: float
) -> th.Tensor:
    """
    PPO's clipped surrogate ``-scale * sum min(r A, clip(r, 1 - eps, 1 + eps) A)``, ``r = pi(a|s,g) / pi_old(a|s,g)``.

    The ratio is taken under the same goal as the advantage, so a hindsight goal's advantage (which carries its
    importance weight against the goal pursued, fixed during the epochs) is bounded by its own trust region. The
    log-ratio is clamped to ``+-MAX_LOG_RATIO``, so the loss stays finite where an old probability had underflowed. At
    ``pi = pi_old`` the gradient is ``-scale * sum A grad log pi``: with ``scale = 1 / E`` that of
    :func:`policy_gradient_loss`.

    :param log_probs: ``[...]`` ``log pi(a|s,g)`` (with gradient).
    :param old_log_probs: same shape, ``log pi_old(a|s,g)`` of the policy that collected the batch.
    :param advantages: same shape (no gradient).
    :param mask: same shape, which terms count.
    :param clip_range: ``eps``.
    :param scale: factor of the sum (``1 / E`` for the estimator's own scale, ``1 / n`` for a mean).
    :return: scalar loss.
    """
    # A row whose old probability underflowed to e^-100 can reach any ratio after one step: bounding the log-ratio keeps
    # the loss finite, and past e^20 the row is so far out of the trust region that its gradient may as well stop.
    ratio = th.exp((log_probs - old_log_probs.detach()).clamp(-MAX_LOG_RATIO, MAX_LOG_RATIO))
    advantages = advantages.detach()
    surrogate = th.min(ratio * advantages, ratio.clamp(1.0 - clip_range, 1.0 + clip_range) * advantages)
    return -th.where(mask, surrogate, 0.0).sum() * scale


def epsilon_mixture_log_probs(log_probs: th.Tensor, epsilon: float, n_actions: int) -> th.Tensor:
    """
    ``log mu(a | s)`` of the behaviour policy ``mu = (1 - epsilon) pi + epsilon / n_actions``, which takes a uniformly
    random action with probability ``epsilon`` and else samples ``pi``.

    :param log_probs: any shape, ``log pi(a | s)`` of the actions taken.
    :param epsilon: in ``[0, 1)``; 0 gives ``log_probs`` back exactly.
    :param n_actions: number of actions.
    :return: same shape.
    """
    log_uniform = math.log(epsilon / n_actions) if epsilon > 0 else -math.inf
    return th.logaddexp(log_probs + math.log1p(-epsilon), log_probs.new_full((), log_uniform))


def approx_kl(log_probs: th.Tensor, old_log_probs: th.Tensor, mask: th.Tensor) -> th.Tensor:
    """
    The ``KL(pi_old || pi)`` estimate ``mean((r - 1) - log r)`` over the terms that count (Schulman's k3, as SB3's PPO).

    :param log_probs: ``[...]`` ``log pi(a|s,g)``.
    :param old_log_probs: same shape, ``log pi_old(a|s,g)``.
    :param mask: same shape.
    :return: scalar tensor, no gradient (0 when nothing counts).
    """
    log_ratio = (log_probs - old_log_probs).detach()[mask]
    if log_ratio.numel() == 0:
        return log_ratio.new_zeros(())
    return (th.exp(log_ratio) - 1.0 - log_ratio).mean()
