"""Slow, obviously-correct reference implementations written as plain loops straight from the equations.

Index convention as in ``sb3_hindsight.common.hindsight``: actions ``a_0 .. a_{L-1}``; the reward after
``a_t`` is ``r[t]``; the per-decision ratio of that reward is the product over ``a_0 .. a_t``.
"""

from __future__ import annotations

import math

import numpy as np


def ratio(log_probs, original_log_probs, i, g, t_last):
    """prod_{k <= t_last} pi(a_k|s_k,g) / pi(a_k|s_k,g_i) for episode i (eq. 3.2)."""
    product = 1.0
    for k in range(t_last + 1):
        product *= math.exp(log_probs[i][g][k] - original_log_probs[i][k])
    return product


def hpg_terms(
    log_probs,
    original_log_probs,
    lengths,
    rewards,
    alive,
    weighted,
    per_decision,
    importance_weights,
    baseline=None,
    gamma=1.0,
):
    """
    The factor of grad log pi(a_t|s_t,g) for every (i, g, t) in HPG / HPG+B (eq. 3.1, 3.2, 3.4-3.6), the reward
    r[t'] discounted by gamma^(t' - t).

    Weighted per-decision: the weight of r[t'] is rho(i,g,t') / sum_j rho(j,g,t') over the episodes j that
    have an action at t'. Weighted whole-trajectory: rho(i,g,L_i-1) / sum_j rho(j,g,L_j-1).
    """
    n_episodes, n_goals = len(lengths), len(log_probs[0])
    horizon = max(lengths)
    terms = np.zeros((n_episodes, n_goals, horizon))

    def weight(i, g, t):
        if not importance_weights:
            return 1.0
        if per_decision:
            own = ratio(log_probs, original_log_probs, i, g, t)
            if not weighted:
                return own
            total = sum(ratio(log_probs, original_log_probs, j, g, t) for j in range(n_episodes) if t < lengths[j])
            return own / total
        own = ratio(log_probs, original_log_probs, i, g, lengths[i] - 1)
        if not weighted:
            return own
        return own / sum(ratio(log_probs, original_log_probs, j, g, lengths[j] - 1) for j in range(n_episodes))

    for g in range(n_goals):
        for i in range(n_episodes):
            for t in range(lengths[i]):
                if not alive[i][g][t]:
                    continue
                value = 0.0
                for t2 in range(t, lengths[i]):
                    value += gamma ** (t2 - t) * weight(i, g, t2) * rewards[i][g][t2]
                if baseline is not None:
                    value -= weight(i, g, t) * baseline[i][g][t]
                terms[i, g, t] = value
    return terms


def gcpg_terms(lengths, rewards, baseline=None, gamma=1.0):
    """GCPG (eq. 2.43) and GCPG+B (eq. 2.44): return after a_t (discounted by gamma), minus b(s_t, g_i, t)."""
    horizon = max(lengths)
    terms = np.zeros((len(lengths), horizon))
    for i, length in enumerate(lengths):
        for t in range(length):
            value = sum(gamma ** (t2 - t) * rewards[i][t2] for t2 in range(t, length))
            if baseline is not None:
                value -= baseline[i][t]
            terms[i, t] = value
    return terms


def surrogate_loss(log_probs, terms, mask):
    """-(1/N) sum_i sum_g sum_t log pi * term over the terms that count."""
    total = 0.0
    for index in np.ndindex(*np.shape(terms)):
        if mask[index]:
            total += log_probs[index] * terms[index]
    return -total / np.shape(terms)[0]


def relabel_episode(achieved_goals, goal, length, reward_fn, terminated_fn, ended_at_own_goal=False):
    """
    Rewards, alive flags and bootstrap flags of one episode relabelled with ``goal``, one call per step.

    ``ended_at_own_goal``: the env terminated the episode because it reached the goal it pursued; if ``goal`` is
    still unachieved at the last action, the relabelled episode was cut short there (bootstrap flag).
    """
    rewards, alive, bootstrap = [], [], []
    ended = False
    for t in range(length):
        info = {"time_step": t + 1}
        alive.append(not ended)
        rewards.append(0.0 if ended else float(reward_fn(achieved_goals[t + 1], goal, info)))
        achieved_now = not ended and bool(terminated_fn(achieved_goals[t + 1], goal, info))
        bootstrap.append(ended_at_own_goal and t == length - 1 and not ended and not achieved_now)
        ended = ended or achieved_now
    return rewards, alive, bootstrap


# ---------------------------------------------------------------------------------------------------------------
# Actor-critics (HAC, HAHC). Values are indexed by state: values[i][g][t] = V(s_t), t = 0 .. T.
# ---------------------------------------------------------------------------------------------------------------
def weighted_per_decision_weight(log_probs, original_log_probs, lengths, i, g, t):
    """rho(i,g,t) / sum_j rho(j,g,t) over the episodes j that have an action at t (eq. 3.6)."""
    own = ratio(log_probs, original_log_probs, i, g, t)
    total = sum(ratio(log_probs, original_log_probs, j, g, t) for j in range(len(lengths)) if t < lengths[j])
    return own / total


def next_value(values, lengths, alive, i, g, t, bootstrap=None):
    """V(s_{t+1}) if the relabelled episode goes on after a_t or its data was cut short there, else 0."""
    if t + 1 < lengths[i] and alive[i][g][t + 1]:
        return values[i][g][t + 1]
    if bootstrap is not None and bootstrap[i][g][t]:
        return values[i][g][t + 1]
    return 0.0


def hac_terms(log_probs, original_log_probs, lengths, rewards, alive, values, bootstrap=None):
    """HAC / HAHC actor (eq. 3.8-3.9): w(i,g,t) * (r[t] + V(s_{t+1}) - V(s_t)) for every alive (i, g, t)."""
    n_episodes, n_goals = len(lengths), len(log_probs[0])
    terms = np.zeros((n_episodes, n_goals, max(lengths)))
    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                if not alive[i][g][t]:
                    continue
                advantage = rewards[i][g][t] + next_value(values, lengths, alive, i, g, t, bootstrap) - values[i][g][t]
                terms[i, g, t] = weighted_per_decision_weight(log_probs, original_log_probs, lengths, i, g, t) * advantage
    return terms


def td_value_targets(lengths, rewards, alive, values, bootstrap=None, gamma=1.0):
    """TD(0) targets r[t] + gamma V(s_{t+1}) (0 after the relabelled episode unless cut short) for every alive (i, g, t)."""
    n_episodes, n_goals = len(lengths), len(rewards[0])
    targets = np.zeros((n_episodes, n_goals, max(lengths)))
    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                if alive[i][g][t]:
                    targets[i, g, t] = rewards[i][g][t] + gamma * next_value(values, lengths, alive, i, g, t, bootstrap)
    return targets


def hindsight_value_targets(
    log_probs, original_log_probs, lengths, rewards, correct_first_action=False, weighted=True, values=None, bootstrap=None
):
    """
    Eq. 3.10, weighted per-decision importance sampling, 0-based: for state s_u the reward r[j] (after a_j),
    j >= u, is weighted by prod_{m=u+1}^{j} (thesis) or prod_{m=u}^{j} (correct_first_action) of the ratios,
    divided (if weighted) by the mean of the same product over the episodes that have an action a_j. Where the
    relabelled episode was cut short after a_j (``bootstrap``), V(s_{j+1}) joins r[j].
    """
    n_episodes, n_goals = len(lengths), len(log_probs[0])
    targets = np.zeros((n_episodes, n_goals, max(lengths)))

    def product(k, g, first, last):
        value = 1.0
        for m in range(first, last + 1):
            value *= math.exp(log_probs[k][g][m] - original_log_probs[k][m])
        return value

    for i in range(n_episodes):
        for g in range(n_goals):
            for u in range(lengths[i]):
                first = u if correct_first_action else u + 1
                total = 0.0
                for j in range(u, lengths[i]):
                    others = [product(k, g, first, j) for k in range(n_episodes) if j < lengths[k]]
                    normaliser = sum(others) / len(others) if weighted else 1.0
                    reward = rewards[i][g][j]
                    if bootstrap is not None and bootstrap[i][g][j]:
                        reward += values[i][g][j + 1]
                    total += reward * product(i, g, first, j) / normaliser
                targets[i, g, u] = total
    return targets


def expected_sarsa_targets(lengths, rewards, alive, q_values, probs, bootstrap=None):
    """
    Eq. 3.12: r[t] + sum_a pi(a|s_{t+1},g) Q(s_{t+1},a,g) (0 after the relabelled episode unless it was cut short
    after a_t); q/probs by state.
    """
    n_episodes, n_goals = len(lengths), len(rewards[0])
    targets = np.zeros((n_episodes, n_goals, max(lengths)))
    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                if not alive[i][g][t]:
                    continue
                value = 0.0
                goes_on = t + 1 < lengths[i] and alive[i][g][t + 1]
                if goes_on or (bootstrap is not None and bootstrap[i][g][t]):
                    value = sum(p * q for p, q in zip(probs[i][g][t + 1], q_values[i][g][t + 1], strict=True))
                targets[i, g, t] = rewards[i][g][t] + value
    return targets


def masked_mse(predictions, targets, mask):
    """Mean of (prediction - target)^2 over the slots that count."""
    total, count = 0.0, 0
    for index in np.ndindex(*np.shape(mask)):
        if mask[index]:
            total += (predictions[index] - targets[index]) ** 2
            count += 1
    return total / max(count, 1)


# ---------------------------------------------------------------------------------------------------------------
# HPPO
# ---------------------------------------------------------------------------------------------------------------
def td_error(rewards, values, lengths, alive, i, g, t, bootstrap=None, gamma=1.0):
    """delta = r[t] + gamma V(s_{t+1}) - V(s_t) (V(s_{t+1}) as next_value)."""
    return rewards[i][g][t] + gamma * next_value(values, lengths, alive, i, g, t, bootstrap) - values[i][g][t]


def hindsight_gae_terms(log_probs, original_log_probs, lengths, rewards, alive, values, bootstrap, gamma, gae_lambda):
    """A(i,g,t) = sum_{t' >= t} (gamma lambda)^(t' - t) w(i,g,t') delta(i,g,t'), w of eq. 3.6, over the relabelled episode."""
    n_episodes, n_goals = len(lengths), len(log_probs[0])
    terms = np.zeros((n_episodes, n_goals, max(lengths)))
    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                if not alive[i][g][t]:
                    continue
                for t2 in range(t, lengths[i]):
                    if alive[i][g][t2]:
                        weight = weighted_per_decision_weight(log_probs, original_log_probs, lengths, i, g, t2)
                        delta = td_error(rewards, values, lengths, alive, i, g, t2, bootstrap, gamma)
                        terms[i, g, t] += (gamma * gae_lambda) ** (t2 - t) * weight * delta
    return terms


def vtrace_targets(log_probs, original_log_probs, lengths, rewards, alive, values, bootstrap, gamma, gae_lambda):
    """
    v(i,g,t) = V(s_t) + sum_{t' >= t} gamma^(t' - t) (prod_{t <= j < t'} lambda min(1, rho_j)) min(1, rho_t') delta_t',
    rho_j = pi(a_j|s_j,g) / pi(a_j|s_j,g_i), over the relabelled episode.
    """
    n_episodes, n_goals = len(lengths), len(log_probs[0])
    targets = np.zeros((n_episodes, n_goals, max(lengths)))

    def truncated(i, g, j):
        return min(1.0, math.exp(log_probs[i][g][j] - original_log_probs[i][j]))

    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                if not alive[i][g][t]:
                    continue
                target = values[i][g][t]
                for t2 in range(t, lengths[i]):
                    if not alive[i][g][t2]:
                        break
                    trace = 1.0
                    for j in range(t, t2):
                        trace *= gae_lambda * truncated(i, g, j)
                    delta = td_error(rewards, values, lengths, alive, i, g, t2, bootstrap, gamma)
                    target += gamma ** (t2 - t) * trace * truncated(i, g, t2) * delta
                targets[i, g, t] = target
    return targets
