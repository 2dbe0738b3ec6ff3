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


def hpg_terms(log_probs, original_log_probs, lengths, rewards, alive, weighted, per_decision, importance_weights, baseline=None):
    """
    The factor of grad log pi(a_t|s_t,g) for every (i, g, t) in HPG / HPG+B (eq. 3.1, 3.2, 3.4-3.6).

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
                    value += weight(i, g, t2) * rewards[i][g][t2]
                if baseline is not None:
                    value -= weight(i, g, t) * baseline[i][g][t]
                terms[i, g, t] = value
    return terms


def gcpg_terms(lengths, rewards, baseline=None):
    """GCPG (eq. 2.43) and GCPG+B (eq. 2.44): return after a_t, minus b(s_t, g_i, t)."""
    horizon = max(lengths)
    terms = np.zeros((len(lengths), horizon))
    for i, length in enumerate(lengths):
        for t in range(length):
            value = sum(rewards[i][t2] for t2 in range(t, length))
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


def relabel_episode(achieved_goals, goal, length, reward_fn, terminated_fn):
    """Rewards and alive flags of one episode relabelled with ``goal``, one call per step."""
    rewards, alive = [], []
    ended = False
    for t in range(length):
        info = {"time_step": t + 1}
        alive.append(not ended)
        rewards.append(0.0 if ended else float(reward_fn(achieved_goals[t + 1], goal, info)))
        if not ended and terminated_fn(achieved_goals[t + 1], goal, info):
            ended = True
    return rewards, alive
